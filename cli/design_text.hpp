// The design flags with a syntax of their own, read the same from the command line and from a
// scenario file's [design] table:
//   --poles: comma-separated continuous-time poles in rad/s, "-80", "-80+80j", "-80-80j",
//            "-80+j80", "-80+80i"; a complex pole implies its conjugate (written once; a pair
//            given explicitly is taken once).
//   --kw:    xR, zi, zi:P, pi, pi:P or a number (design/reference_gain.hpp says what each is).
#pragma once

#include <string_view>

#include "design/polynomial.hpp"
#include "design/reference_gain.hpp"

namespace slimo::cli {

// Throws DesignError naming the malformed entry.
[[nodiscard]] design::Roots parse_pole_list(std::string_view text);

// Throws DesignError on a malformed MODE.
[[nodiscard]] design::ReferenceGainChoice parse_reference_gain(std::string_view text);

}  // namespace slimo::cli
