#include "cli/version.hpp"

#include <fmt/format.h>

namespace slimo::cli {

std::string version_text(const VersionInfo& v) {
  return fmt::format("slimo {} (revision {}, {} build, {})", v.version, v.revision, v.build_type,
                     v.compiler);
}

}  // namespace slimo::cli
