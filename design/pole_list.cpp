#include "design/pole_list.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "design/design_error.hpp"

namespace slimo::design {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) {
    s.remove_suffix(1);
  }
  return s;
}

std::optional<double> number(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
  }
  double v = 0.0;
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

// Imaginary part written "80j", "j80", "80i", "i80", "j" (= 1).
std::optional<double> imaginary(std::string_view s) {
  s = trim(s);
  if (s.empty()) {
    return std::nullopt;
  }
  if (s.back() == 'j' || s.back() == 'i') {
    s.remove_suffix(1);
  } else if (s.front() == 'j' || s.front() == 'i') {
    s.remove_prefix(1);
  } else {
    return std::nullopt;
  }
  s = trim(s);
  if (s.empty()) {
    return 1.0;
  }
  if (s == "*") {
    return std::nullopt;
  }
  if (s.front() == '*') {
    s.remove_prefix(1);
  } else if (s.back() == '*') {
    s.remove_suffix(1);
  }
  return number(s);
}

std::optional<Complex> parse_one(std::string_view text) {
  const std::string_view s = trim(text);
  if (const auto re = number(s)) {
    return Complex(*re, 0.0);
  }
  // Split at the last '+' or '-' that is not a leading sign nor an exponent sign.
  for (std::size_t i = s.size(); i-- > 1;) {
    const char c = s[i];
    if ((c == '+' || c == '-') && s[i - 1] != 'e' && s[i - 1] != 'E') {
      const auto re = number(s.substr(0, i));
      const auto im = imaginary(s.substr(i + 1));
      if (re && im) {
        return Complex(*re, c == '-' ? -*im : *im);
      }
      return std::nullopt;
    }
  }
  if (const auto im = imaginary(s)) {
    return Complex(0.0, *im);
  }
  return std::nullopt;
}

bool contains(const Roots& roots, const Complex& p) {
  for (const auto& r : roots) {
    if (std::abs(r - p) <= 1e-12 * std::max(1.0, std::abs(p))) {
      return true;
    }
  }
  return false;
}

}  // namespace

Roots parse_pole_list(std::string_view text) {
  Roots given;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const auto pole = parse_one(item);
    if (!pole) {
      throw DesignError(
          fmt::format("malformed pole '{}' in --poles: write a real number or a+bj (e.g. -80+80j)",
                      trim(item)));
    }
    given.push_back(*pole);
    if (comma == std::string_view::npos) {
      break;
    }
    start = comma + 1;
  }
  Roots poles;
  for (const auto& p : given) {
    poles.push_back(p);
    if (p.imag() != 0.0 && !contains(given, std::conj(p))) {
      poles.push_back(std::conj(p));
    }
  }
  sort_roots(poles);
  return poles;
}

std::string format_pole(const Complex& p) {
  if (p.imag() == 0.0) {
    return fmt::format("{:.6g}", p.real());
  }
  return fmt::format("{:.6g} {} j{:.6g}", p.real(), p.imag() < 0 ? '-' : '+', std::abs(p.imag()));
}

}  // namespace slimo::design
