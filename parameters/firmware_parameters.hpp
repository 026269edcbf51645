// The TOML parameter set (host) to the binary set the firmware runs, and back to words.
#pragma once

#include <string>

#include "firmware/parameter_set.hpp"
#include "firmware/parameter_validation.hpp"
#include "parameters/parameter_file.hpp"

namespace slimo::parameters {

// Converts and seals (CRC). Throws ParameterFileError when the set cannot be expressed
// (more segments than the firmware holds, a state-space plant).
[[nodiscard]] firmware::ParameterSet to_firmware(const ParameterFile& p);

// "field K_R: inconsistent with the structure" (segment index added where it applies).
[[nodiscard]] std::string describe(const firmware::ValidationResult& r);

// to_firmware, then the firmware's own validation; throws ParameterFileError naming the
// offending field: "params.toml: the firmware rejects the set: field travel: out of range".
[[nodiscard]] firmware::ParameterSet to_valid_firmware(const ParameterFile& p,
                                                       const std::string& origin);

}  // namespace slimo::parameters
