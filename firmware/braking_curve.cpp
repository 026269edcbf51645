#include "firmware/braking_curve.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include "firmware/limiter.hpp"
#include "firmware/measurement.hpp"

namespace slimo::firmware {
namespace {

// floor(c) without the library's call: from 2^23 on every float is a whole number.
float count_floor(float c) {
  if (!(std::fabs(c) < 8388608.0F)) {
    return c;
  }
  const auto whole = static_cast<float>(static_cast<std::int32_t>(c));  // toward zero
  return whole > c ? whole - 1.0F : whole;
}

// The distance over which a sample's braking at a_b stops the axis: a_b T_E^2 / (2 T_theta).
float landing_distance(const ParameterSet& p, float a_b) {
  return a_b * p.T_E * p.T_E / (2.0F * p.T_theta);
}

// The acceleration at the current limit in `direction` with the load held at rest, for the
// inertia time constant T_m: (phi i_max - m_r) / T_m (5.85).
float limit_acceleration(const ParameterSet& p, float direction, float i_hold, float T_m) {
  return (p.phi * p.i_max - direction * p.phi * i_hold) / T_m;
}

// Whether the axis, a sample later, is on or beyond the ideal characteristic (5.93): below
// n_max the stage still accelerates it at the current limit during that sample.
bool reaches_curve(const ParameterSet& p, float distance, float speed, float direction, float a_b,
                   const BrakingState& s) {
  const float T = p.T_E;
  const float a_now = speed < 0.98F * p.n_max
                          ? limit_acceleration(p, direction, s.i_hold, planned_inertia(p, s))
                          : 0.0F;
  const float speed_ahead = speed + a_now * T;
  const float ahead = distance - (speed * T + 0.5F * a_now * T * T) / p.T_theta;
  return ahead <= 0.0F || speed_ahead >= std::sqrt(2.0F * p.T_theta * a_b * ahead);  // (5.93)
}

// The acceleration along the motion `along`, or the nearest the current limit allows with the
// load held (5.85): the landing's second sample then stops what the first could not.
float within_current_limit(const ParameterSet& p, float along, float direction, float i_hold,
                           float T_m) {
  const float current = direction * T_m * along / p.phi + i_hold;
  return direction * (apply_limit(current, p.i_max).w - i_hold) * p.phi / T_m;
}

// The landing's last current: the one whose impulse, from the first sample's current `first`
// through this sample and back to i_hold when the linear loop takes over, is the sample's
// `planned` current held for T_E. The analog loop moves its current at current_slew (5.46), so
// a step u - u_1 gives up (u - u_1) |u - u_1| / (2 slew) of the impulse and the return adds
// u |u| / (2 slew) (u = i - i_hold): solved by Newton's method, the step within one sample.
float landing_current(const ParameterSet& p, float first, float planned, float i_hold) {
  if (!(p.current_slew > 0.0F)) {
    return planned;
  }
  const float S = p.current_slew;
  const float T = p.T_E;
  const float u1 = first - i_hold;
  const float wanted = (planned - i_hold) * T;
  float u = planned - i_hold;
  for (int k = 0; k < 2; ++k) {
    const float rise = apply_limit(u - u1, S * T).w;
    u = u1 + rise;
    const float impulse =
        u * T - rise * std::fabs(rise) / (2.0F * S) + u * std::fabs(u) / (2.0F * S);
    const float slope = T - std::fabs(rise) / S + std::fabs(u) / S;
    u -= (impulse - wanted) / slope;
  }
  return i_hold + u1 + apply_limit(u - u1, S * T).w;
}

// The weights of the least-squares parabola's slope at the newest of kMotionSamples values, the
// newest at x = 0 and the one j samples older at x = -j: row 1 of the normal matrix' inverse.
constexpr std::array<float, kMotionSamples> slope_weights() {
  double S[5] = {};  // sums of x^0 .. x^4
  for (int j = 0; j < kMotionSamples; ++j) {
    double power = 1.0;
    for (double& sum : S) {
      sum += power;
      power *= -static_cast<double>(j);
    }
  }
  const double det = S[0] * (S[2] * S[4] - S[3] * S[3]) - S[1] * (S[1] * S[4] - S[2] * S[3]) +
                     S[2] * (S[1] * S[3] - S[2] * S[2]);
  const double row[3] = {(S[2] * S[3] - S[1] * S[4]) / det, (S[0] * S[4] - S[2] * S[2]) / det,
                         (S[1] * S[2] - S[0] * S[3]) / det};
  std::array<float, kMotionSamples> w{};
  for (int j = 0; j < kMotionSamples; ++j) {
    const double x = -static_cast<double>(j);
    w[static_cast<std::size_t>(j)] = static_cast<float>(row[0] + row[1] * x + row[2] * x * x);
  }
  return w;
}

inline constexpr std::array<float, kMotionSamples> kSlopeWeights = slope_weights();

}  // namespace

bool uses_braking_curve(const ParameterSet& p) {
  return p.speed_limit_mode == SpeedLimitMode::BrakingCurve && !is_speed_control(p.structure);
}

float held_target(const ParameterSet& p, float theta_c, float direction) {
  const float c = theta_c * p.N_cap;
  const float first = count_floor(c);
  // Read within one count of theta_c: the count first and the next, and first - 1 when theta_c
  // lies on a count boundary; the axis in [first - 1 (or first), first + 2) counts.
  float low = c == first ? first - 1.0F : first;
  float high = first + 2.0F;
  if (direction > 0.0F) {  // and not a count past theta_c
    high = high < c + 1.0F ? high : c + 1.0F;
  } else {
    low = low > c - 1.0F ? low : c - 1.0F;
  }
  return 0.5F * (low + high) / p.N_cap;
}

MotionEstimate estimate_motion(const ParameterSet& p, MotionHistory& h, float theta_y,
                               float measured_n) {
  MotionEstimate m;
  const float newest = theta_y - h.position;  // this reading's residual; h's are one older
  h.filled = static_cast<std::uint8_t>(h.filled < kMotionSamples ? h.filled + 1U : kMotionSamples);
  m.valid = h.filled == kMotionSamples;
  // The residuals' slope per sample: the fit's, or what the measured speed says.
  float slope = (measured_n - h.speed) * p.T_E / p.T_theta;
  if (m.valid) {
    slope = kSlopeWeights[0] * newest;
    for (std::size_t j = 1; j < kMotionSamples; ++j) {
      slope += kSlopeWeights[j] * h.residuals[j - 1];
    }
  }
  m.n = h.speed + slope * p.T_theta / p.T_E;
  // The model anchored on this reading and this speed: its motion moves by a line, which each
  // fit takes whole, so the residuals (shifted by one, the newest first) lose that line and
  // stay small.
  float line = -newest;          // the line's value j samples back, negated
  float older = h.residuals[0];  // the residual that moves to j (shifted by one)
  for (std::size_t j = 1; j < kMotionSamples; ++j) {
    const float here = h.residuals[j];
    line += slope;
    h.residuals[j] = older + line;
    older = here;
  }
  h.residuals[0] = 0.0F;
  h.position = theta_y;
  h.speed = m.n;
  return m;
}

void predict_motion(const ParameterSet& p, MotionHistory& h, const BrakingState& s, float current) {
  const float T = p.T_E;
  const float g = p.phi / planned_inertia(p, s);  // d n/dt per unit of current (5.85)
  const float step = current - h.current;
  float rise = p.current_slew > 0.0F ? std::fabs(step) / p.current_slew : 0.0F;
  rise = rise < T ? rise : T;
  const float rate = step > 0.0F ? p.current_slew : -p.current_slew;
  // The current's rise at the slew (5.46), then the current held for the rest of the sample;
  // the distance in n seconds, over T_theta at the end (5.15).
  float distance = 0.0F;
  if (rise > 0.0F) {
    const float a = g * (h.current - s.i_hold);
    distance = rise * (h.speed + rise * (0.5F * a + g * rate * rise / 6.0F));
    h.speed += rise * (a + 0.5F * g * rate * rise);
    h.current += rate * rise;
  } else {
    h.current = current;
  }
  const float held = T - rise;
  const float a_held = g * (h.current - s.i_hold);
  distance += held * (h.speed + 0.5F * a_held * held);
  h.position += distance / p.T_theta;
  h.speed += a_held * held;
}

float planned_inertia(const ParameterSet& p, const BrakingState& s) {
  return p.T_m / s.acceleration_ratio;
}

float planned_deceleration(const ParameterSet& p, float direction, const BrakingState& s) {
  // A load along the motion (m_r with the sign of the speed) helps the braking (5.91, 5.92).
  const float torque = p.phi * p.braking_current + direction * p.phi * s.i_hold;
  const float floor = 0.1F * p.phi * p.braking_current;
  return (torque > floor ? torque : floor) / planned_inertia(p, s);
}

void learn_acceleration(const ParameterSet& p, BrakingState& s, float n, float w1,
                        bool accelerating_stage) {
  const float limit = p.gains.k_i * p.i_max;
  const float direction = n > 0.0F ? 1.0F : -1.0F;
  const bool at_limit = accelerating_stage && direction * w1 >= limit * (1.0F - 1e-6F) &&
                        std::fabs(n) < 0.95F * p.n_max;
  if (at_limit && s.samples_at_limit >= 2) {
    // The change of n over the last sample at the limit, against the design's T_m's (5.85).
    const float measured = direction * (n - s.previous_speed) / p.T_E;
    const float modelled = limit_acceleration(p, direction, s.i_hold, p.T_m);
    if (modelled > 0.0F) {
      float ratio =
          s.acceleration_ratio + kRatioFilter * (measured / modelled - s.acceleration_ratio);
      ratio = ratio < kRatioMin ? kRatioMin : ratio;
      s.acceleration_ratio = ratio > kRatioMax ? kRatioMax : ratio;
    }
  }
  s.samples_at_limit =
      at_limit
          ? static_cast<std::uint8_t>(s.samples_at_limit < 255U ? s.samples_at_limit + 1U : 255U)
          : static_cast<std::uint8_t>(0U);
  s.previous_speed = n;
}

void learn_from_step(const ParameterSet& p, BrakingState& s, float e, float n, float w1,
                     bool accelerating_stage, bool stage_limited, float i_integrator) {
  const float i_hold = s.i_hold;
  learn_acceleration(p, s, n, w1, accelerating_stage);
  if (std::fabs(e) > kRestCounts / p.N_cap) {
    s.approach = e > 0.0F ? 1.0F : -1.0F;
  } else if (!stage_limited) {
    // The integrator's current, not w_1: its feedback of the count changes in a hold's limit
    // cycle would bias a low-pass of w_1, the integrator's share is their mean (5.114d).
    s.i_hold += kHoldFilter * (i_integrator - i_hold);  // (5.61a)
  }
}

BrakingDemand no_braking(const BrakingState& state) {
  BrakingDemand d;
  d.next = state;
  d.next.phase = BrakingPhase::Off;
  d.next.landing_current = 0.0F;
  return d;
}

BrakingDemand braking_demand(const ParameterSet& p, float e, float n, const BrakingState& state) {
  BrakingDemand d = no_braking(state);
  if (state.phase == BrakingPhase::Landing) {  // the landing's committed second sample
    d.engaged = true;
    d.current = state.landing_current + state.i_hold;
    d.next.phase = BrakingPhase::Braking;
    return d;
  }
  const bool toward = e * n > 0.0F;
  if (state.phase == BrakingPhase::Braking && (!toward || at_rest(p, e, n))) {
    d.hand_over = true;  // on the target, or past it by a count's fraction
    return d;
  }
  const float speed = std::fabs(n);
  const float direction = n > 0.0F ? 1.0F : -1.0F;
  const float a_b = planned_deceleration(p, direction, state);
  const float T_m = planned_inertia(p, state);
  const float T = p.T_E;
  // A new braking needs an axis moving toward the target faster than a sample's braking
  // stops (the linear loop keeps slower motion, and the noise of a reading at rest).
  if (state.phase == BrakingPhase::Off &&
      (!toward || speed < a_b * T ||
       !reaches_curve(p, std::fabs(e), speed, direction, a_b, state))) {
    return d;
  }
  const float distance = std::fabs(e);
  const float a = speed * speed / (2.0F * p.T_theta * distance);  // (5.88): stop on the target
  d.engaged = true;
  d.next.phase = BrakingPhase::Braking;
  float along = -a;             // the acceleration along the motion
  if (speed <= 2.0F * a * T) {  // the stop within two samples: the dead-beat landing
    along = within_current_limit(p, (p.T_theta * distance - 1.5F * speed * T) / (T * T), direction,
                                 state.i_hold, T_m);
    d.next.phase = BrakingPhase::Landing;
  }
  d.current = direction * T_m * along / p.phi + state.i_hold;  // (5.85)
  if (d.next.phase == BrakingPhase::Landing) {
    // The second sample stops the speed the first leaves, its mean current reached through
    // the analog loop's rise from the first's.
    const float second = -direction * T_m * (speed + along * T) / (T * p.phi) + state.i_hold;
    d.next.landing_current = landing_current(p, d.current, second, state.i_hold) - state.i_hold;
  }
  return d;
}

bool far_from_target(const ParameterSet& p, float e, const BrakingState& s) {
  const float direction = e > 0.0F ? 1.0F : -1.0F;
  const float landing = landing_distance(p, planned_deceleration(p, direction, s));
  const float floor = 8.0F / p.N_cap;
  return std::fabs(e) > 4.0F * (landing > floor ? landing : floor);
}

bool at_rest(const ParameterSet& p, float e, float n) {
  const float count = 1.0F / p.N_cap;
  return std::fabs(e) <= kRestCounts * count && std::fabs(n) <= speed_quantum(p);  // (3.9)
}

}  // namespace slimo::firmware
