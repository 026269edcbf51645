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
};

// The current over one sample interval: from `start` it ramps at the bridge's full voltage
// for `rise` seconds, di/dt = slope, then holds `end` to the interval's end.
struct CurrentInterval {
  double start = 0.0, rise = 0.0, slope = 0.0, end = 0.0;
};

// Interval k runs from sample k to k + 1. The current rises at the bridge's full voltage,
// r_a T_a di/dt = +-u_max - phi n - r_a i (5.8, 5.47: n the motor's speed from its encoder,
// i the rise's mean current), until it reaches w_1 / k_i, then holds it on average (the
// hysteresis band's middle, 4.11); it starts at 0.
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
