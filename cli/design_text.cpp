#include "cli/design_text.hpp"

#include <optional>
#include <string>

#include <fmt/format.h>

#include "cli/numbers.hpp"
#include "design/design_error.hpp"

namespace slimo::cli {

using design::Complex;
using design::Roots;
using ReferenceGainChoice = design::ReferenceGainChoice;

namespace {

double kw_number(std::string_view s, std::string_view whole) {
  if (const auto v = finite_number(s)) {
    return *v;
  }
  throw design::DesignError(
      fmt::format("malformed --kw '{}': use xR, zi, zi:P, pi, pi:P or a number", whole));
}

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
  return finite_number(s);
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
      throw design::DesignError(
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
  design::sort_roots(poles);
  return poles;
}

ReferenceGainChoice parse_reference_gain(std::string_view text) {
  ReferenceGainChoice c;
  const auto with_pole = [&](ReferenceGainChoice::Kind kind, std::string_view rest) {
    c.kind = kind;
    if (text.find(':') != std::string_view::npos) {
      c.pole_given = true;
      c.value = kw_number(rest, text);
      if (c.value >= 0.0) {
        throw design::DesignError(
            fmt::format("--kw {}: the pole to cancel must be real and < 0", text));
      }
    }
    return c;
  };
  if (text == "xR") {
    c.kind = ReferenceGainChoice::Kind::IntegratorAtRest;
    return c;
  }
  if (text == "zi" || text.starts_with("zi:")) {
    return with_pole(ReferenceGainChoice::Kind::CancelSampled,
                     text.substr(text.size() > 2 ? 3 : 2));
  }
  if (text == "pi" || text.starts_with("pi:")) {
    return with_pole(ReferenceGainChoice::Kind::CancelContinuous,
                     text.substr(text.size() > 2 ? 3 : 2));
  }
  c.kind = ReferenceGainChoice::Kind::Value;
  c.value = kw_number(text, text);
  return c;
}

}  // namespace slimo::cli
