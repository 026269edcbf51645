// What the identification knows of the drive that ran an experiment, and the current its
// analog loop made of the streamed w_1 (thesis 4.11, 5.47): the mechanics' input, the same
// for every kind of axis.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/parameter_set.hpp"
#include "identification/experiment_record.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::identification {

// What is known of the drive that ran the experiment.
struct KnownDrive {
  plant_models::PlantParameters plant;  // r_a, T_a, phi, u_max, T_theta, N_cap (mechanics ignored)
  firmware::ParameterSet parameters;    // k_i, T_E, the current limit
  bool current_sense = false;           // it measured its current (the record carries it)
};

// The current over one sample interval: from `start` it rises to the hysteresis band for
// `rise` seconds (the chord, di/dt = slope), then holds `end` to the interval's end: the
// level that gives the interval the current's own integral, the ripple's partial periods
// included. rise = T_E when the current does not reach the band within the interval.
struct CurrentInterval {
  double start = 0.0, rise = 0.0, slope = 0.0, end = 0.0;
};

// Interval k runs from sample k to k + 1. When the record carries the board's measured current,
// each interval holds that mean (its rise shaped as the emulation has it); else the analog loop
// emulated over the record as the
// board runs it (4.11, 5.6): the comparator flips where s = w_1 - k_i i leaves +-delta_sh, the
// bridge holds +-u_max between flips, and each piece is the exact exponential of
// r_a T_a di/dt = +-u_max - phi n - r_a i (5.8, n the motor's speed from its encoder); the
// ripple's phase carries from interval to interval; it starts at 0 with the comparator high.
[[nodiscard]] std::vector<CurrentInterval> current_intervals(const KnownDrive& d,
                                                             const ExperimentRecord& r);

// An input that ramps, then holds, over each interval (as CurrentInterval), times `gain`,
// integrated once and twice from the first sample: the values at every sample, exactly.
struct RampIntegrals {
  std::vector<double> once, twice;
};
[[nodiscard]] RampIntegrals integrals_of(const std::vector<CurrentInterval>& u, double T_E,
                                         double gain);

// The warning when the current could not follow w_1 (the bridge's voltage short of it) in
// more than 1 % of the intervals, or w_1 sat at the current limit in more than 20 % of the
// samples (the excitation clipped), else nullopt.
[[nodiscard]] std::optional<std::string> saturation_warning(const KnownDrive& d,
                                                            const ExperimentRecord& r);

// The warning when a model fits the counts worse than a count rms (`floor`: what the
// quantization alone leaves; `unlike`: what an axis unlike the model has), else nullopt.
[[nodiscard]] std::optional<std::string> residual_warning(double rms_counts, std::string_view model,
                                                          double floor, std::string_view unlike);

}  // namespace slimo::identification
