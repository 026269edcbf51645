#include "io/output_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace slimo::io {

namespace {

std::string message_of(const std::filesystem::path& path, std::string_view reason) {
  std::string m = "cannot write ";
  m += path.string();
  m += ": ";
  m += reason;
  return m;
}

}  // namespace

OutputError::OutputError(const std::filesystem::path& path, std::string_view reason)
    : std::runtime_error(message_of(path, reason)) {}

OutputFile::OutputFile(std::filesystem::path path, Mode mode) : path_(std::move(path)) {
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) {
    throw OutputError(path_, "it is a directory");
  }
  errno = 0;
  file_ = std::fopen(path_.c_str(), mode == Mode::Binary ? "wb" : "w");
  if (file_ == nullptr) {
    fail(errno);
  }
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : path_(std::move(other.path_)), file_(std::exchange(other.file_, nullptr)) {}

OutputFile::~OutputFile() {
  if (file_ != nullptr) {
    (void)std::fclose(file_);
  }
}

void OutputFile::fail(int error_number) const {
  throw OutputError(path_, error_number != 0 ? std::strerror(error_number) : "write failed");
}

void OutputFile::write(std::string_view bytes) {
  if (file_ == nullptr) {
    throw OutputError(path_, "the file is closed");
  }
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    fail(errno);
  }
}

void OutputFile::flush() {
  errno = 0;
  if (file_ != nullptr && std::fflush(file_) != 0) {
    fail(errno);
  }
}

void OutputFile::close() {
  if (file_ == nullptr) {
    return;
  }
  errno = 0;
  const bool flushed = std::fflush(file_) == 0;
  const int flush_errno = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed) {
    fail(flush_errno);
  }
  if (!closed) {
    fail(errno);
  }
}

void write_file(const std::filesystem::path& path, std::string_view bytes, OutputFile::Mode mode) {
  OutputFile f(path, mode);
  f.write(bytes);
  f.close();
}

}  // namespace slimo::io
