#include "parameters/toml_reader.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "io/output_paths.hpp"

namespace slimo::parameters {

toml::table TomlReader::parse() const {
  try {
    io::check_input_file(file_);
  } catch (const std::invalid_argument& e) {
    throw ParameterFileError(e.what());
  }
  try {
    return toml::parse_file(file_);
  } catch (const toml::parse_error& e) {
    throw ParameterFileError(
        fmt::format("{}:{}: {}", file_, e.source().begin.line, e.description()));
  }
}

void TomlReader::fail(const toml::node& n, const std::string& message) const {
  throw ParameterFileError(fmt::format("{}:{}: {}", file_, n.source().begin.line, message));
}

void TomlReader::missing(const toml::table& t, std::string_view section,
                         std::string_view key) const {
  throw ParameterFileError(
      fmt::format("{}:{}: missing key '{}' in [{}]", file_, t.source().begin.line, key, section));
}

const toml::node& TomlReader::required(const toml::table& t, std::string_view key,
                                       std::string_view section) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    missing(t, section, key);
  }
  return *n;
}

const toml::table& TomlReader::table(const toml::table& t, std::string_view key,
                                     std::string_view section) const {
  const toml::node& n = required(t, key, section);
  if (!n.is_table()) {
    fail(n, fmt::format("'{}' in [{}] must be a table", key, section));
  }
  return *n.as_table();
}

double TomlReader::real(const toml::table& t, std::string_view key,
                        std::string_view section) const {
  const toml::node& n = required(t, key, section);
  if (!(n.is_floating_point() || n.is_integer())) {
    fail(n, fmt::format("'{}' in [{}] must be a number", key, section));
  }
  const double v = *n.value<double>();
  if (!std::isfinite(v)) {
    fail(n, fmt::format("'{}' in [{}] must be finite", key, section));
  }
  return v;
}

std::int64_t TomlReader::integer(const toml::table& t, std::string_view key,
                                 std::string_view section) const {
  const toml::node& n = required(t, key, section);
  if (!n.is_integer()) {
    fail(n, fmt::format("'{}' in [{}] must be an integer", key, section));
  }
  return *n.value<std::int64_t>();
}

std::string TomlReader::text(const toml::table& t, std::string_view key,
                             std::string_view section) const {
  const toml::node& n = required(t, key, section);
  if (!n.is_string()) {
    fail(n, fmt::format("'{}' in [{}] must be a string", key, section));
  }
  return *n.value<std::string>();
}

void TomlReader::only(const toml::table& t, std::string_view section, const KeySet& allowed) const {
  for (const auto& [key, node] : t) {
    if (!allowed.contains(key.str())) {
      fail(node, fmt::format("unknown key '{}' in [{}]", key.str(), section));
    }
  }
}

}  // namespace slimo::parameters
