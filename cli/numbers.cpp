#include "cli/numbers.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace slimo::cli {

namespace {

std::string refusal(std::string_view text) {
  return fmt::format("'{}' is not a finite number", text);
}

}  // namespace

double parse_number(std::string_view text, std::string_view what) {
  if (const auto v = finite_number(text)) {
    return *v;
  }
  throw std::runtime_error(fmt::format("{}: {}", what, refusal(text)));
}

std::pair<std::string, double> parse_assignment(std::string_view text, std::string_view flag,
                                                std::string_view form) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::runtime_error(fmt::format("{} '{}': write {}", flag, text, form));
  }
  const std::string name(text.substr(0, eq));
  return {name, parse_number(text.substr(eq + 1), fmt::format("{} {}", flag, name))};
}

CLI::Validator finite_number_check() {
  return {
      [](const std::string& text) { return finite_number(text) ? std::string() : refusal(text); },
      ""};  // no description: the help keeps CLI11's FLOAT
}

CLI::Validator bounded_number_check(double lo, double hi, const std::string& advice) {
  return {[lo, hi, advice](const std::string& text) {
            const auto v = finite_number(text);
            if (!v) {
              return refusal(text);
            }
            if (*v < lo || *v > hi) {
              return fmt::format("'{}' is not from {:g} to {:g}; {}", text, lo, hi, advice);
            }
            return std::string();
          },
          ""};
}

CLI::Validator positive_number_check(double hi, const std::string& advice, const std::string& what,
                                     const std::string& example) {
  const CLI::Validator bounded = bounded_number_check(0.0, hi, advice);
  return {[bounded, what, example](std::string& text) {
            std::string refused = bounded(text);
            if (refused.empty() && finite_number(text) == 0.0) {
              refused = fmt::format("'{}': {} must be > 0 {}", text, what, example);
            }
            return refused;
          },
          ""};
}

}  // namespace slimo::cli
