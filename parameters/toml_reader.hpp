// Strict reading of TOML tables: every error names the file, the line and the key, and a
// key the schema does not know is an error (never silently ignored).
#pragma once

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace slimo::parameters {

class ParameterFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using KeySet = std::set<std::string, std::less<>>;

class TomlReader {
 public:
  explicit TomlReader(std::string file) : file_(std::move(file)) {}

  // Parses the file; throws ParameterFileError "file:line: reason".
  [[nodiscard]] toml::table parse() const;

  [[noreturn]] void fail(const toml::node& n, const std::string& message) const;
  [[noreturn]] void missing(const toml::table& t, std::string_view section,
                            std::string_view key) const;

  [[nodiscard]] const toml::table& table(const toml::table& t, std::string_view key,
                                         std::string_view section) const;
  [[nodiscard]] double real(const toml::table& t, std::string_view key,
                            std::string_view section) const;
  [[nodiscard]] std::int64_t integer(const toml::table& t, std::string_view key,
                                     std::string_view section) const;
  [[nodiscard]] std::string text(const toml::table& t, std::string_view key,
                                 std::string_view section) const;
  // Every key of t must be in `allowed`.
  void only(const toml::table& t, std::string_view section, const KeySet& allowed) const;

  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  [[nodiscard]] const toml::node& required(const toml::table& t, std::string_view key,
                                           std::string_view section) const;
  std::string file_;
};

}  // namespace slimo::parameters
