// What `slimo --version` says: the release, the git revision it was built from and how.
#pragma once

#include <string>

namespace slimo::cli {

struct VersionInfo {
  const char* version;     // the project's VERSION (CMakeLists.txt)
  const char* revision;    // git describe --always --dirty of the build's sources, or "unknown"
  const char* build_type;  // CMAKE_BUILD_TYPE
  const char* compiler;    // the C++ compiler's id and version
};

// Defined by the build (cmake/version_info.cmake), up to date with every build.
extern const VersionInfo kVersionInfo;

// "slimo 0.1.0 (revision 56cf3a7c1d2e, Release build, GNU 12.2.0)".
[[nodiscard]] std::string version_text(const VersionInfo& v = kVersionInfo);

}  // namespace slimo::cli
