// The paths of one command. Outputs on distinct paths: `--trace X --candump X` would leave one of
// them silently overwritten by the other (or an input overwritten by an output), so a command
// refuses it before it runs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace slimo::io {

// A file a command reads or writes, named by what the user gave ("--trace", "--plot's
// script", "--scenario").
struct NamedPath {
  std::string what;
  std::filesystem::path path;
};

// Throws std::invalid_argument "WHAT and WHAT name one file, PATH: give each output its own
// path" when two of the paths (empty ones left out) are one file. A device that is neither a
// regular file nor a folder (/dev/null, /dev/full) may be named more than once.
void check_distinct(const std::vector<NamedPath>& paths);

// An input file a command is about to read: throws std::invalid_argument "PATH: no such file"
// or "PATH: is a folder, not a file", so that no stream's own message ("basic_filebuf::
// underflow ... Is a directory") reaches the user.
void check_input_file(const std::filesystem::path& path);

}  // namespace slimo::io
