// The TOML parameter set (host) to the binary set the firmware runs, and back to words.
#pragma once

#include <optional>
#include <string>
#include <string_view>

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

// The DAC settings against the one range (firmware/parameter_validation.hpp), named as the
// caller shows them (a flag, a file's key): "--dac-bits 1 is out of range: the DAC has 2 to 24
// bits". Nothing when both are valid.
[[nodiscard]] std::optional<std::string> dac_settings_error(int bits, double full_scale,
                                                            std::string_view bits_name,
                                                            std::string_view full_scale_name);

// Throws ParameterFileError when the set's current limit k_i i_max exceeds the DAC's full
// scale (the drive would refuse the set), saying what to change.
void check_current_limit_fits_dac(const firmware::ParameterSet& p, double full_scale,
                                  const std::string& origin);

}  // namespace slimo::parameters
