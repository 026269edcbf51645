// Parsing of --poles lists: comma-separated continuous-time poles in rad/s.
// "-80", "-80+80j", "-80-80j", "-80+j80", "-80+80i"; a complex pole implies its conjugate
// (written once; a pair given explicitly is taken once).
#pragma once

#include <string_view>

#include "design/polynomial.hpp"

namespace slimo::design {

// Throws DesignError naming the malformed entry.
[[nodiscard]] Roots parse_pole_list(std::string_view text);

// "-53.33", "-80 + 80j" style text of one pole.
[[nodiscard]] std::string format_pole(const Complex& p);

}  // namespace slimo::design
