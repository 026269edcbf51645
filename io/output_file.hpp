// A file the host writes (trace, candump log, plot script, parameter set, sweep table) with
// every write checked: a full disk, a directory, /dev/full or a failed close is an
// OutputError naming the path and the reason, never a silent truncation.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace slimo::io {

// A write that failed: what() is "cannot write PATH: REASON".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& path, std::string_view reason);
};

class OutputFile {
 public:
  enum class Mode { Text, Binary };
  // Opens (truncates) path for writing; throws OutputError when it cannot.
  explicit OutputFile(std::filesystem::path path, Mode mode = Mode::Text);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) = delete;
  // Closes without checking (an exception is already on its way); call close() to know.
  ~OutputFile();

  // Throws OutputError when the bytes cannot be written.
  void write(std::string_view bytes);
  // Flushes to the kernel (so that a reader of a live log sees the lines); throws on failure.
  void flush();
  // Flushes and closes; throws OutputError when either fails (ENOSPC shows up here).
  void close();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  [[noreturn]] void fail(int error_number) const;

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

// Writes the whole of bytes to path, checked (open, write, close).
void write_file(const std::filesystem::path& path, std::string_view bytes,
                OutputFile::Mode mode = OutputFile::Mode::Text);

}  // namespace slimo::io
