// The time-optimal bound of a position step (thesis 5.6.4 extended by the current's rise).
//
// No controller can bring the axis from rest to rest over the step faster than the bang-bang
// profile of its limits: the bridge at +u_max until the current reaches +i_max, the current
// held there until the speed reaches n_max (or the bridge's voltage runs out), the speed held,
// then the bridge at -u_max until the current reaches -i_max and that current held until the
// speed is zero, at the step. The braking starts at the one instant that puts the stop on the
// target (found by bisection; the stop position grows with it). Each phase is integrated
// exactly on the plant's linear model with its constant input (5.8-5.14):
//   di/dt = (u - phi n - r_a i) / (r_a T_a)      dn/dt = (phi i - m_r - k_v n - m_c) / T_m
//   dtheta/dt = n / T_theta
// with the constant load torque m_r and the dry friction m_c opposing the motion. Two
// idealizations make it a bound, not a prediction: the current is held at its limit without
// ripple (the mean of the hysteresis band), and at n_max it drops at once to the value that
// holds the speed. It ends when the axis is at rest on the target (the current's fall to the
// holding value after is not counted). With n_max reached and no rise, it is the trapezoid of
// (5.85-5.88): t = |step| T_theta / n_max + n_max T_m / 2 (1 / (phi i_max - m) + 1 / (phi i_max
// + m)), m = m_r + m_c along the step.
//
// The two-mass axis has the bound of its rigid equivalent: the inertia T_M + T_L on one shaft
// (its elastic modes can only make a move slower).
#pragma once

#include <optional>
#include <vector>

#include "plant_models/plant_parameters.hpp"

namespace slimo::design {

struct BoundRequest {
  plant_models::PlantParameters plant;
  double step = 0.0;            // from rest at 0; either sign
  double i_max = 1.0;           // the current limit (its mean: k_i i_max / k_i)
  std::optional<double> n_max;  // the speed limit; none: the bridge's voltage alone
  double load_torque = 0.0;     // m_r, constant, > 0 opposes positive speed
  double coulomb = 0.0;         // dry friction while moving (load and motor), opposing motion
  double viscous = 0.0;         // k_v
};

// One instant of the bound's trajectory, in the step's coordinates (signs as the step's).
struct BoundSample {
  double t = 0.0, i = 0.0, n = 0.0, theta = 0.0;
};

struct TimeOptimalBound {
  double time_s = 0.0;            // from the step to rest on the target
  double braking_start_s = 0.0;   // when the bridge reverses
  double peak_speed = 0.0;        // |n| at most
  bool rigid_equivalent = false;  // a two-mass plant's bound, on T_M + T_L
};

// What a bound is of, as the reports say it: "rigid", or "rigid equivalent (T_M + T_L)".
[[nodiscard]] const char* bound_model(bool rigid_equivalent);

// Throws DesignError naming why no move exists (the load beyond the current limit, a zero or
// non-finite step, the bridge unable to drive the current limit).
[[nodiscard]] TimeOptimalBound time_optimal_bound(const BoundRequest& r);

// The bound's trajectory sampled every `dt` (and at its end), for a plot beside a run.
[[nodiscard]] std::vector<BoundSample> time_optimal_profile(const BoundRequest& r, double dt);

}  // namespace slimo::design
