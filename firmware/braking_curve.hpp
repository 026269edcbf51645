// The braking curve: a speed stage that brakes on the ideal characteristic of 5.6.4 instead of
// the segments that approximate it (5.6.6-5.6.8), and lands the axis on its target.
//
// Far from the target (beyond four landing distances) the stage demands n_max outright, so
// that the current limit accelerates the axis as the time-optimal bound does; nearer, the
// linear loop's own demand, limited to n_max (2.24). The current is held through a sample, so
// the characteristic is taken in whole samples: braking at the deceleration d from the speed n
// takes N - 1 samples at d and the rest of n in the last, N = ceil(|n| / (d T_E)), over
//   T_theta |e| = (N - 1/2) |n| T_E - d T_E^2 N (N - 1) / 2        (5.88 summed sample by sample)
// which is the ideal n^2 / (2 d) plus at most d T_E^2 / 8. Once the axis, moving toward the
// target faster than it can brake within a sample, would pass that characteristic at
//   a_b = (phi i_b + m_r) / T_m                                          (5.93 in whole samples)
// within the next sample (still accelerating at the current limit below n_max), with the
// braking current i_b and the load torque m_r = phi i_hold along the motion (5.91), the stage
// demands every sample the current of the d that stops the axis on the target from where it is,
//   phi i = -sign(n) T_m d + phi i_hold                              (5.85)
// so that a current that lags, a load or an inertia that differ from the model's are corrected
// at the next sample instead of accumulating (each sample re-plans from the measured state),
// and an axis that follows keeps one d to the end. Within two samples of the stop it lands:
// two currents, this sample's and the next's (committed: its reading, a count coarse at that
// speed, is not used), that bring the axis to rest on the target through the analog loop's
// slew (5.46) from the current it holds now and back to i_hold (landing_currents). Then, or
// once a braking axis has reached its target (e n <= 0), the linear loop holds the axis with
// its integrator set to the value at rest on the target with the load held (5.114d) from that
// very step: the hand-over is bumpless.
//
// The distance is taken from the middle of the count read (the encoder reads the count the
// axis is in, 5.16) to the held target (held_target below), and the speed the stage plans with
// is the motion estimate's (estimate_motion below), which the counts' noise hides less than
// the observer's. i_hold is the current that held the axis at its last rest (5.61a:
// i^s = m_r / phi), a low-pass of the integrator's holding current while the axis is within
// kRestCounts of its set point.
#pragma once

#include <cstdint>

#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

// The readings the motion estimate fits (estimate_motion).
inline constexpr std::uint8_t kMotionSamples = 16;

// Within this many counts of its set point, below one count per sample, the axis rests.
inline constexpr float kRestCounts = 2.0F;
// The low-pass of the holding current at rest: its share of each new sample (10 samples).
inline constexpr float kHoldFilter = 0.1F;
// The acceleration ratio is fitted to the readings at the current limit: from kFitMinimum of
// them, once the fit is within kFitPrecision of the acceleration for a count's quantization, up
// to kFitSamples, and kept in a range (an inertia from half to twice the design's).
inline constexpr std::uint8_t kFitMinimum = 6;
inline constexpr std::uint8_t kFitSamples = 200;
inline constexpr float kFitPrecision = 0.02F;
inline constexpr float kRatioMin = 0.5F, kRatioMax = 2.0F;
// Steps at n_max below the current limit before the loop's current is taken for the load.
inline constexpr std::uint8_t kCruiseSettle = 12;

enum class BrakingPhase : std::uint8_t {
  Off = 0,      // the speed limit (or the linear loop) has the stage
  Braking = 1,  // on the curve, re-planned every sample
  Landing = 2,  // the dead-beat landing's second sample comes next
};

// The motion estimate's history: the readings less the motion the demanded currents cause on
// the planned axis, newest first, and the model's state at the next reading.
struct MotionHistory {
  float residuals[kMotionSamples] = {};
  float position = 0.0F;    // theta the model predicts at the next reading
  float speed = 0.0F;       // n the model predicts there
  float current = 0.0F;     // the current the analog loop has reached in the model
  std::uint8_t filled = 0;  // the residuals read so far, up to kMotionSamples
};

struct MotionEstimate {
  bool valid = false;  // kMotionSamples readings seen: n is the fit's
  float n = 0.0F;      // the speed now
};

// The braking curve's part of the controller state.
struct BrakingState {  // the floats first, the bytes together: the law copies it every step
  float landing_current = 0.0F;  // the committed second sample's current, load excluded
  float i_hold = 0.0F;           // the current that held the last rest (5.61a)
  // The acceleration the axis shows at the current limit over the one the set's T_m gives:
  // T_m / T_m,true for an inertia that differs from the design's (5.85), learned while the
  // stage accelerates at the limit, kept across moves.
  float acceleration_ratio = 1.0F;
  float fit_origin = 0.0F;        // the first reading the fit took, counts along the motion
  float fit_sums[3] = {};         // its sums of y, x y and x^2 y (learn_acceleration)
  float fit_acceleration = 0.0F;  // the last fit the ratio took, counts a sample squared
  float fit_direction = 1.0F;     // that move's direction
  float approach = 1.0F;          // the direction of the last move toward a set point
  float linear_target = 0.0F;     // the held target left to the linear loop (linear_only)
  BrakingPhase phase = BrakingPhase::Off;
  std::uint8_t samples_at_limit = 0;  // steps in a row accelerating at the current limit
  std::uint8_t cruise_samples = 0;    // steps in a row at n_max below the current limit
  // A braking that ended away from its target (a load the drive had not held, pushing it back)
  // leaves that target to the linear loop until the set point moves: the stage's full-current
  // moves would only repeat.
  bool linear_only = false;
};

struct BrakingDemand {
  bool engaged = false;    // the stage brakes (the speed limiter's place is taken)
  bool hand_over = false;  // the axis is on its target: the linear loop takes it from here
  float current = 0.0F;    // the current it demands, signed
  BrakingState next;       // the state after the step
};

// The inertia time constant the stage plans with: T_m over the learned acceleration ratio.
[[nodiscard]] float planned_inertia(const ParameterSet& p, const BrakingState& s);

// The deceleration planned for braking in direction `direction` (+1, -1 of the motion):
// (phi i_b + m_r) / T_m with the load along the motion, at least a tenth of phi i_b / T_m.
[[nodiscard]] float planned_deceleration(const ParameterSet& p, float direction,
                                         const BrakingState& s);

// s after a step that put w_1 on the current reference `w1` with the error e and the speed n:
// while the stage accelerates at the current limit in the direction of motion, the ratio is
// the curvature of the least-squares parabola through the readings (the error's counts) since
// the first whole sample at the limit, over the acceleration the design's T_m gives there.
void learn_acceleration(const ParameterSet& p, BrakingState& s, float e, float n, float w1,
                        bool accelerating_stage);

// The acceleration ratio from the last fit against the acceleration the design's T_m gives at
// the current limit with the load held now.
void refresh_ratio(const ParameterSet& p, BrakingState& s);

// learn_acceleration; near the set point (the stage out of limitation, within kRestCounts) the
// holding current's low-pass of i_integrator, the current the integrator holds with (5.114d,
// 5.61a); the direction of a move toward a set point farther than that: what a step teaches
// the braking curve.
void learn_from_step(const ParameterSet& p, BrakingState& s, float e, float n, float w1,
                     bool accelerating_stage, bool stage_limited, float i_integrator);

// The position the drive holds for the set point theta_c, approached in `direction`: the middle
// of the positions where the reading is within one count of theta_c and the axis not a count
// past it (the encoder reads the count the axis is in, 5.16: on a count boundary three counts
// read in position, inside a count two).
[[nodiscard]] float held_target(const ParameterSet& p, float theta_c, float direction);

// The speed now from the reading theta_y and the last kMotionSamples - 1 before it: a
// least-squares parabola through the readings less the motion the demanded currents cause on
// the planned axis (d n/dt = phi (i - i_hold) / T_m with the analog loop's rise at
// current_slew, 5.46); its free parabola takes what the model leaves out (an inertia or a load
// that differ). Until kMotionSamples readings are in, measured_n. h takes the reading, its
// model anchored on it and on the speed; the drive keeps h, as it keeps its speed observer.
[[nodiscard]] MotionEstimate estimate_motion(const ParameterSet& p, MotionHistory& h, float theta_y,
                                             float measured_n);

// h's model advanced over the coming sample with the current demanded now.
void predict_motion(const ParameterSet& p, MotionHistory& h, const BrakingState& s, float current);

// Whether the set's control law runs the braking curve: its mode on a position structure.
[[nodiscard]] bool uses_braking_curve(const ParameterSet& p);

// The stage left to the speed limit: the state with no braking under way.
[[nodiscard]] BrakingDemand no_braking(const BrakingState& state);

// The braking stage for the error e = theta_c - theta_y and the speed n (both per-unit).
[[nodiscard]] BrakingDemand braking_demand(const ParameterSet& p, float e, float n,
                                           float current_now, const BrakingState& state);

// Whether the axis is far enough from its set point for the stage to demand n_max outright.
[[nodiscard]] bool far_from_target(const ParameterSet& p, float e, const BrakingState& s);

// Whether the axis rests at its set point: |e| within kRestCounts, |n| below a count a sample.
[[nodiscard]] bool at_rest(const ParameterSet& p, float e, float n);

}  // namespace slimo::firmware
