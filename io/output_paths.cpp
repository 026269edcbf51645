#include "io/output_paths.hpp"

#include <stdexcept>
#include <system_error>

namespace slimo::io {

namespace {

// A path as one spelling of its file: absolute, ".." and symbolic links resolved as far as the
// file exists.
std::filesystem::path identity(const std::filesystem::path& p) {
  std::error_code ignored;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(p, ignored);
  return resolved.empty() ? std::filesystem::absolute(p) : resolved;
}

bool is_device(const std::filesystem::path& p) {
  std::error_code ignored;
  const auto status = std::filesystem::status(p, ignored);
  return std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
         !std::filesystem::is_directory(status);
}

}  // namespace

void check_distinct(const std::vector<NamedPath>& paths) {
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (paths[i].path.empty() || is_device(paths[i].path)) {
      continue;
    }
    const std::filesystem::path a = identity(paths[i].path);
    for (std::size_t j = i + 1; j < paths.size(); ++j) {
      if (!paths[j].path.empty() && identity(paths[j].path) == a) {
        throw std::invalid_argument(paths[i].what + " and " + paths[j].what + " name one file, " +
                                    paths[i].path.string() + ": give each output its own path");
      }
    }
  }
}

void check_input_file(const std::filesystem::path& path) {
  std::error_code ignored;
  const auto status = std::filesystem::status(path, ignored);
  if (!std::filesystem::exists(status)) {
    throw std::invalid_argument(path.string() + ": no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw std::invalid_argument(path.string() + ": is a folder, not a file; name the file in it");
  }
}

}  // namespace slimo::io
