// The frequency response of an axis from its current to an encoder's position, estimated from
// an experiment's samples by Welch's method (averaged periodograms of Hann-windowed,
// half-overlapping segments, each segment's trend removed: H = S_yu / S_uu), for the model's
// positions and the measured ones alike, so that the two are compared through the same
// estimator (its bias near the Nyquist frequency, the sampling's delay) on the same input.
#pragma once

#include <vector>

namespace slimo::identification {

struct FrequencyPoint {
  double f = 0.0;  // Hz
  // Per-unit position per per-unit phi i; phase in degrees, unwrapped from the lowest
  // frequency.
  double measured_magnitude = 0.0, measured_phase = 0.0;
  double model_magnitude = 0.0, model_phase = 0.0;
};

// input[k]: the mean over the interval from sample k to k + 1; measured[k], model[k]: the
// position at sample k. Empty when there are fewer than 64 samples.
[[nodiscard]] std::vector<FrequencyPoint> compare_responses(const std::vector<double>& input,
                                                            const std::vector<double>& measured,
                                                            const std::vector<double>& model,
                                                            double T_E);

}  // namespace slimo::identification
