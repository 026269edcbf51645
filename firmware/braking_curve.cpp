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

// The distance (in n seconds, T_theta e) the sampled braking at the deceleration d covers from
// the speed v: N - 1 samples at d and the rest of v in the last, N = ceil(v / (d T_E)) (the
// current is held through a sample). It is the ideal characteristic's v^2 / (2 d) (5.88) plus
// d T_E^2 f (1 - f) / 2, f = N - v / (d T_E): at most an eighth of a sample's braking more.
float sampled_braking_distance(const ParameterSet& p, float v, float d) {
  const float T = p.T_E;
  const float samples = v / (d * T);
  const float f = count_floor(samples) + 1.0F - samples;
  const float fraction = f < 1.0F ? f : 0.0F;  // samples whole: the last at d too
  return v * v / (2.0F * d) + d * T * T * fraction * (1.0F - fraction) / 2.0F;
}

// Whether the axis, a sample later, is on or beyond the sampled braking characteristic at a_b
// (5.93 in whole samples): below n_max the stage still accelerates it at the current limit
// during that sample.
bool reaches_curve(const ParameterSet& p, float distance, float speed, float direction, float a_b,
                   const BrakingState& s) {
  const float T = p.T_E;
  const float a_now = speed < 0.98F * p.n_max
                          ? limit_acceleration(p, direction, s.i_hold, planned_inertia(p, s))
                          : 0.0F;
  const float speed_ahead = speed + a_now * T;
  const float ahead = distance - (speed * T + 0.5F * a_now * T * T) / p.T_theta;
  // The analog loop reverses the current at its slew (5.46): over that time the braking's
  // deceleration comes on linearly, as if it began half of it later.
  const float reversal = p.current_slew > 0.0F
                             ? (a_now + a_b) * planned_inertia(p, s) / (p.phi * p.current_slew)
                             : 0.0F;
  return ahead <= 0.0F || p.T_theta * ahead <= sampled_braking_distance(p, speed_ahead, a_b) +
                                                   0.5F * speed_ahead * reversal;
}

// The braking that stops the axis on the target from the speed v at the distance e, in whole
// samples: N - 1 at the deceleration d and the rest of v in the last (sampled_braking_distance),
// which covers T_theta e = (N - 1/2) v T_E - d T_E^2 N (N - 1) / 2 (5.88 summed sample by
// sample). N is ceil(r) of r = v / (d T_E), which lies within a quarter sample below the ideal
// characteristic's 2 T_theta e / (v T_E): the two counts of samples around it are tried.
struct SampledBraking {
  float deceleration = 0.0F;
  float samples = 2.0F;  // N, at least two
};

SampledBraking sampled_braking(const ParameterSet& p, float e, float v) {
  const float T = p.T_E;
  const float D = p.T_theta * e;
  const float top = count_floor(2.0F * D / (v * T)) + 1.0F;
  for (float N = top; N >= top - 1.0F && N >= 2.0F; N -= 1.0F) {
    const float d = 2.0F * ((N - 0.5F) * v * T - D) / (T * T * N * (N - 1.0F));
    if (d > 0.0F && (N - 1.0F) * d * T <= v && v <= N * d * T) {
      return {d, N};
    }
  }
  // Within two samples of the stop (or rounding at a whole count of samples): the ideal
  // characteristic's deceleration (5.88 with n_1 = 0), its samples rounded up.
  const float ideal = v * v / (2.0F * D);
  const float N = count_floor(v / (ideal * T)) + 1.0F;
  return {ideal, N > 2.0F ? N : 2.0F};
}

// A current's move from a to b begun at tau through the analog loop's slew S (5.46), against
// an instant step: the charge it leaves out, q = (b - a) |b - a| / (2 S), and that charge's
// first moment, q tau + (b - a)^3 / (6 S^2) (a triangle whose centroid lies a third of its
// rise after tau); with their derivatives by b (by a they are the negatives).
struct SlewDeficit {
  float charge = 0.0F, moment = 0.0F, d_charge = 0.0F, d_moment = 0.0F;
};

SlewDeficit slew_deficit(float a, float b, float tau, float S) {
  SlewDeficit d;
  if (S > 0.0F) {
    const float step = b - a;
    const float size = std::fabs(step);
    d.charge = step * size / (2.0F * S);
    d.moment = d.charge * tau + step * step * step / (6.0F * S * S);
    d.d_charge = size / S;
    d.d_moment = tau * size / S + step * step / (2.0F * S * S);
  }
  return d;
}

// The landing's two currents along the motion, relative to i_hold: u1 now, u2 the next sample.
// The current x(t) = i - i_hold, moving through the slew from c0 to u1, to u2 at T_E and back
// to 0 at 2 T_E when the linear loop takes over, stops the axis moving at v on the target
// D = T_theta e ahead when  g int x dt = -v  and  g int t x dt = -D  (d n/dt = g x with
// g = phi / T_m, 5.85; from now to rest the axis covers v t_end + g int (t_end - t) x dt).
// Newton's method from the instant steps' solution, the two-sample dead beat
// g u1 = (D - 1.5 v T_E) / T_E^2, g u2 = -(v + g u1 T_E) / T_E. A u1 beyond the current limit
// is clipped; u2 then stops the speed alone.
struct LandingCurrents {
  float first = 0.0F, second = 0.0F;
};

LandingCurrents landing_currents(const ParameterSet& p, float c0, float v, float D, float g,
                                 float u1_low, float u1_high) {
  const float T = p.T_E;
  const float S = p.current_slew;
  if (S > 0.0F) {  // this sample's current within what the slew reaches in it
    u1_low = u1_low > c0 - S * T ? u1_low : c0 - S * T;
    u1_high = u1_high < c0 + S * T ? u1_high : c0 + S * T;
  }
  const float charge = -v / g;              // int x dt
  const float moment = -D / g;              // int t x dt
  const float A = charge / T;               // u1 + u2 without slew
  const float B = 2.0F * moment / (T * T);  // u1 + 3 u2 without slew
  LandingCurrents u{A - 0.5F * (B - A), 0.5F * (B - A)};
  bool clipped = false;
  for (int k = 0; k < 2; ++k) {
    if (u.first < u1_low || u.first > u1_high) {
      u.first = u.first < u1_low ? u1_low : u1_high;
      clipped = true;
    }
    const SlewDeficit d1 = slew_deficit(c0, u.first, 0.0F, S);
    const SlewDeficit d2 = slew_deficit(u.first, u.second, T, S);
    const SlewDeficit d3 = slew_deficit(u.second, 0.0F, 2.0F * T, S);
    const float f0 = T * (u.first + u.second) - d1.charge - d2.charge - d3.charge - charge;
    const float f1 =
        0.5F * T * T * (u.first + 3.0F * u.second) - d1.moment - d2.moment - d3.moment - moment;
    const float j02 = T - d2.d_charge + d3.d_charge;
    if (clipped) {  // the speed alone, with u2
      u.second -= f0 / j02;
      continue;
    }
    const float j01 = T - d1.d_charge + d2.d_charge;
    const float j11 = 0.5F * T * T - d1.d_moment + d2.d_moment;
    const float j12 = 1.5F * T * T - d2.d_moment + d3.d_moment;
    const float det = j01 * j12 - j02 * j11;
    u.first -= (f0 * j12 - j02 * f1) / det;
    u.second -= (j01 * f1 - j11 * f0) / det;
  }
  if (S > 0.0F) {  // and the next's within what it reaches from there
    u.second = u.first + apply_limit(u.second - u.first, S * T).w;
  }
  return u;
}

// A count of steps in a row that a condition held: one more while it holds (up to 255), else 0.
std::uint8_t steps_in_a_row(std::uint8_t count, bool holds) {
  return holds ? static_cast<std::uint8_t>(count < 255U ? count + 1U : 255U) : std::uint8_t{0};
}

// The acceleration (twice the x^2 coefficient) of the least-squares parabola through m values
// y_j at x = j = 0 .. m - 1, from the sums of y, x y and x^2 y: the projection on the discrete
// orthogonal polynomial of degree 2, P_2(j) = 6 j^2 - 6 (m - 1) j + (m - 1)(m - 2), whose
// squares sum to m (m^2 - 1)(m^2 - 4) / 5.
float fitted_acceleration(const float (&sums)[3], float m) {
  if (m < 3.0F) {
    return 0.0F;
  }
  const float projection =
      6.0F * sums[2] - 6.0F * (m - 1.0F) * sums[1] + (m - 1.0F) * (m - 2.0F) * sums[0];
  return 60.0F * projection / (m * (m * m - 1.0F) * (m * m - 4.0F));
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

void refresh_ratio(const ParameterSet& p, BrakingState& s) {
  // The acceleration the design's T_m gives at the limit with the load held (5.85), in counts
  // a sample squared (d n/dt T_E^2 N_cap / T_theta).
  const float modelled =
      limit_acceleration(p, s.fit_direction, s.i_hold, p.T_m) * p.T_E * p.T_E * p.N_cap / p.T_theta;
  if (s.fit_acceleration > 0.0F && modelled > 0.0F) {
    const float ratio = s.fit_acceleration / modelled;
    s.acceleration_ratio = ratio < kRatioMin ? kRatioMin : ratio > kRatioMax ? kRatioMax : ratio;
  }
}

void learn_acceleration(const ParameterSet& p, BrakingState& s, float e, float n, float w1,
                        bool accelerating_stage) {
  const float limit = p.gains.k_i * p.i_max;
  const float direction = n > 0.0F ? 1.0F : -1.0F;
  const bool at_limit = accelerating_stage && direction * w1 >= limit * (1.0F - 1e-6F) &&
                        std::fabs(n) < 0.95F * p.n_max;
  // This reading follows a whole sample at the limit (the first, through the current's rise,
  // only moves the parabola): the fit takes it, up to kFitSamples.
  const std::uint8_t j = s.samples_at_limit;
  if (at_limit && j >= 1U && j <= kFitSamples) {
    const float y = -direction * e * p.N_cap;  // counts along the motion
    if (j == 1U) {
      s.fit_origin = y;
      s.fit_sums[0] = s.fit_sums[1] = s.fit_sums[2] = 0.0F;
    }
    const float x = static_cast<float>(j - 1U);
    const float rel = y - s.fit_origin;
    s.fit_sums[0] += rel;
    s.fit_sums[1] += x * rel;
    s.fit_sums[2] += x * x * rel;
    const float a = fitted_acceleration(s.fit_sums, static_cast<float>(j));
    // The fit's noise from a count's quantization (a uniform error of 1/sqrt(12) counts on each
    // reading): 12 / sqrt(12 Q) for the squares' sum Q = m (m^2 - 1)(m^2 - 4) / 5; the ratio
    // follows the fit once that is within kFitPrecision of the acceleration (at T_E = 2.5 ms
    // after some 6 readings, at 250 us, where a sample moves a hundred times less, after 35).
    const float m = static_cast<float>(j);
    const float squares = m * (m * m - 1.0F) * (m * m - 4.0F) / 5.0F;
    const bool precise = 12.0F * a * a * squares * kFitPrecision * kFitPrecision >= 144.0F;
    if (j >= kFitMinimum && precise) {  // against the design's T_m (refresh_ratio)
      s.fit_acceleration = a;
      s.fit_direction = direction;
      refresh_ratio(p, s);
    }
  }
  s.samples_at_limit = steps_in_a_row(s.samples_at_limit, at_limit);
}

void learn_from_step(const ParameterSet& p, BrakingState& s, float e, float n, float w1,
                     bool accelerating_stage, bool stage_limited, float i_integrator) {
  const float i_hold = s.i_hold;
  learn_acceleration(p, s, e, n, w1, accelerating_stage);
  const bool cruising = accelerating_stage && std::fabs(n) >= 0.97F * p.n_max &&
                        std::fabs(w1) < p.gains.k_i * p.i_max * (1.0F - 1e-6F);
  s.cruise_samples = steps_in_a_row(s.cruise_samples, cruising);
  if (std::fabs(e) > kRestCounts / p.N_cap) {
    s.approach = e > 0.0F ? 1.0F : -1.0F;
    // Cruising at n_max below the current limit, settled, the loop's current is what holds
    // the speed against the load (5.61a in motion, friction included): the load a first move
    // did not know, or one that changed; the inertia the fit saw is re-read with it.
    if (s.cruise_samples >= kCruiseSettle) {
      s.i_hold += kHoldFilter * (w1 / p.gains.k_i - i_hold);
      refresh_ratio(p, s);
    }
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

BrakingDemand braking_demand(const ParameterSet& p, float e, float n, float current_now,
                             const BrakingState& state) {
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
  // Stop on the target (5.88), in whole samples.
  const SampledBraking plan = sampled_braking(p, distance, speed);
  d.engaged = true;
  d.next.phase = BrakingPhase::Braking;
  if (plan.samples > 2.0F) {
    d.current = -direction * T_m * plan.deceleration / p.phi + state.i_hold;  // (5.85)
    return d;
  }
  // The stop within two samples: the landing, through the current's slew (5.46), committed.
  const float hold = direction * state.i_hold;  // the current limit along the motion from it
  const LandingCurrents u =
      landing_currents(p, direction * (current_now - state.i_hold), speed, p.T_theta * distance,
                       p.phi / T_m, -p.i_max - hold, p.i_max - hold);
  d.current = direction * u.first + state.i_hold;
  d.next.landing_current = direction * u.second;
  d.next.phase = BrakingPhase::Landing;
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
