// The one reading of a number from text for every tool (flags, values with units, --set):
// the whole text as a finite number, as std::from_chars reads it.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>

namespace slimo::plant_models {

// No sign '+', no blanks, no trailing characters, no nan or inf; nothing otherwise.
[[nodiscard]] inline std::optional<double> finite_number(std::string_view text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

}  // namespace slimo::plant_models
