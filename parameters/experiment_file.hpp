// An identification experiment in a TOML file (slimo identify --experiment FILE.toml): the
// drive's identification set (firmware/identification_set.hpp) in its own units, each key
// left out taken from the command's default experiment. Every key: docs/identification.md.
//
//   [experiment]
//   kind = "steps"      # steps | prbs | chirp
//   amplitude = 0.3     # |w_1| of the excitation, per-unit current reference
//   duration = 3.0      # [s]
//   travel = 0.3        # the window theta_0 +- travel, per-unit position
//   speed_limit = 0.9   # per-unit speed
//   period = 0.15       # [s]: the square wave's period, a PRBS bit
//   f_start = 1.0       # [Hz], chirp
//   f_end = 50.0        # [Hz], chirp
//   k_p = 6.0           # the centring loop: w_1 per unit of position error
//   k_d = 10.0          # w_1 per unit of speed
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "firmware/identification_set.hpp"
#include "firmware/parameter_set.hpp"

namespace slimo::parameters {

struct ExperimentFile {
  firmware::IdentificationSet set{};              // sealed
  std::string path;                               // empty: the command's default experiment
  std::map<std::string, int, std::less<>> lines;  // each key the file gives: its line

  // "PATH:LINE: key" for the key that holds field f (the first of f_start/f_end, of k_p/k_d),
  // "PATH (key: the default)" when the file leaves it out, "the default experiment's key"
  // without a file.
  [[nodiscard]] std::string where(firmware::IdentificationField f) const;
};

// The file's [experiment] over `defaults`; throws ParameterFileError with file:line and the
// key (an unknown key, a non-number, an unknown kind).
[[nodiscard]] ExperimentFile read_experiment_file(const std::filesystem::path& path,
                                                  const firmware::IdentificationSet& defaults);

// Why the drive with parameters p refuses the experiment when it starts at theta_0, in words
// with the key and the bound it broke; nullopt when it can run.
[[nodiscard]] std::optional<std::string> experiment_refusal(const ExperimentFile& e,
                                                            const firmware::ParameterSet& p,
                                                            float theta_0);

}  // namespace slimo::parameters
