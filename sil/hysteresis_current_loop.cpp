#include "sil/hysteresis_current_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "firmware/digital_current_loop.hpp"
#include "plant_models/switched_plant.hpp"

namespace slimo::sil {

using plant_models::AffineDynamics;
using plant_models::LinearEvent;

namespace {

// ds/dt = a (A x + g0 + B u) = a A x + a g0 + (a B) u.
struct SlidingTerms {
  plant_models::StateRow aA;
  double ag0 = 0.0;
  double aB = 0.0;
};

SlidingTerms terms(const AffineDynamics& plant, const plant_models::StateVector& B,
                   const SwitchingLaw& law) {
  return {law.a * plant.A, law.a.dot(plant.g), law.a.dot(B)};
}

}  // namespace

double DigitalCurrentLoop::step() const {
  return adc_full_scale / std::ldexp(1.0, adc_bits - 1);
}

std::int32_t DigitalCurrentLoop::code(double i) const {
  const double codes = std::ldexp(1.0, adc_bits - 1);
  return static_cast<std::int32_t>(std::clamp(std::round(i / step()), -codes, codes - 1.0));
}

double DigitalCurrentLoop::reading(double i) const {
  return code(i) * step();
}

bool HysteresisCurrentLoop::on_time(double t, const SwitchingLaw& law,
                                    const plant_models::StateVector& x) {
  if (s_.kind != CurrentLoopKind::Digital) {
    return false;
  }
  const int before = comparator_;
  if (s_.digital.pwm) {
    if (t >= next_sample_) {
      pwm_update(law, x);
    }
    return comparator_ != before;
  }
  if (t >= decision_time_) {
    comparator_ = decision_ != 0 ? decision_ : comparator_;
    decision_time_ = std::numeric_limits<double>::infinity();
  }
  if (t >= next_sample_) {
    take_sample(t, law, x);
  }
  return comparator_ != before;
}

namespace {

// The firmware's own law on the ADC's code of i (firmware/digital_current_loop.hpp): the
// hybrid loop's s = w_1 - k_i i, w_1 = law.b, k_i = -law.a(i). The level it decides, or 0 to
// keep `comparator`.
int sampled_decision(const CurrentLoopSettings& s, const SwitchingLaw& law,
                     const plant_models::StateVector& x, int comparator) {
  constexpr auto kI = plant_models::SwitchedPlant::kI;
  const firmware::CurrentSensing sensing{static_cast<float>(s.digital.step()), 0,
                                         static_cast<float>(-law.a(kI)),
                                         static_cast<float>(s.delta_sh)};
  const auto held = comparator > 0 ? firmware::BridgeLevel::Max : firmware::BridgeLevel::Min;
  const firmware::BridgeLevel level = firmware::digital_current_decision(
      sensing, static_cast<float>(law.b), s.digital.code(x(kI)), held);
  return level == held ? 0 : static_cast<int>(level);
}

}  // namespace

// A digital PWM's update: the duty decided at the last sample is loaded (the preload), and at
// the middle of the longer pulse the current is sampled for the next.
void HysteresisCurrentLoop::pwm_update(const SwitchingLaw& law,
                                       const plant_models::StateVector& x) {
  comparator_ = decision_ != 0 ? decision_ : comparator_;
  decision_ = 0;
  const bool bottom = sample_ % 2 == 0;
  if (bottom == (comparator_ > 0)) {
    decision_ = sampled_decision(s_, law, x, comparator_);
  }
  next_sample_ = sample_time(++sample_);
}

double HysteresisCurrentLoop::next_pwm_edge(double t) const {
  const double half_high = 0.25 * (1.0 + comparator_ * s_.pwm_duty);
  const double periods = 0.5 * (t * s_.digital.sample_rate - s_.digital.sample_phase);
  const double start = floor_exact(periods);
  const double phase = periods - start;
  const double next = phase < half_high         ? start + half_high
                      : phase < 1.0 - half_high ? start + 1.0 - half_high
                                                : start + 1.0 + half_high;
  const double edge = (2.0 * next + s_.digital.sample_phase) / s_.digital.sample_rate;
  return edge > t ? edge : t + 1e-12;  // strictly later, as the analog PWM's
}

void HysteresisCurrentLoop::take_sample(double t, const SwitchingLaw& law,
                                        const plant_models::StateVector& x) {
  decision_ = sampled_decision(s_, law, x, comparator_);
  next_sample_ = sample_time(++sample_);
  if (s_.digital.adc_delay > 0.0) {
    decision_time_ = t + s_.digital.adc_delay;
  } else if (decision_ != 0) {
    comparator_ = decision_;
  }
}

double HysteresisCurrentLoop::next_edge(double t) const {
  if (digital_pwm()) {
    return std::min(next_sample_, next_pwm_edge(t));
  }
  if (s_.kind == CurrentLoopKind::Digital) {
    return std::min(next_sample_, decision_time_);
  }
  if (s_.kind != CurrentLoopKind::Pwm) {
    return std::numeric_limits<double>::infinity();
  }
  const double duty_high = 0.5 * (1.0 + comparator_ * s_.pwm_duty);
  const double cycles = t * s_.pwm_frequency + s_.pwm_phase;
  const double start = std::floor(cycles);
  const double phase = cycles - start;
  const double next = phase < duty_high ? start + duty_high : start + 1.0;
  // Guard against rounding at an edge: always strictly later.
  const double edge = (next - s_.pwm_phase) / s_.pwm_frequency;
  return edge > t ? edge : t + 1e-12;
}

double HysteresisCurrentLoop::u_eq(const AffineDynamics& plant, const plant_models::StateVector& B,
                                   const SwitchingLaw& law,
                                   const plant_models::StateVector& x) const {
  const SlidingTerms k = terms(plant, B, law);
  return -(k.aA.dot(x) + k.ag0) / k.aB;  // ds/dt = 0 (1.15)
}

AffineDynamics HysteresisCurrentLoop::dynamics(const AffineDynamics& plant,
                                               const plant_models::StateVector& B,
                                               const SwitchingLaw& law, double t) const {
  AffineDynamics d = plant;
  if (sliding_) {
    // dx/dt = M (A x + g0), M = 1 - B a / (a B): the sliding-mode dynamics (1.17-1.19).
    const plant_models::StateMatrix M =
        plant_models::StateMatrix::Identity(plant.A.rows(), plant.A.cols()) -
        B * law.a / law.a.dot(B);
    d.A = M * plant.A;
    d.g = M * plant.g;
    return d;
  }
  d.g += B * level(t);
  return d;
}

void HysteresisCurrentLoop::events(const AffineDynamics& plant, const plant_models::StateVector& B,
                                   const SwitchingLaw& law, int first_id,
                                   std::vector<LinearEvent>& out) const {
  if (s_.kind == CurrentLoopKind::Digital) {
    return;  // the bridge changes at samples only, time events
  }
  if (s_.kind != CurrentLoopKind::Ideal) {
    // The comparator flips when s leaves the hysteresis band on the other side (5.6).
    LinearEvent e;
    e.a = law.a;
    e.b = comparator_ > 0 ? law.b + s_.delta_sh : law.b - s_.delta_sh;
    e.direction = comparator_ > 0 ? -1 : +1;
    e.id = first_id;
    out.push_back(e);
    return;
  }
  if (!sliding_) {
    LinearEvent e;  // reaching the switching surface s = 0 (1.12)
    e.a = law.a;
    e.b = law.b;
    e.direction = comparator_ > 0 ? -1 : +1;
    e.id = first_id;
    out.push_back(e);
    return;
  }
  // Sliding: leave when u_eq reaches u_max or u_min (1.16).
  const SlidingTerms k = terms(plant, B, law);
  for (const int bound : {+1, -1}) {
    LinearEvent e;
    e.a = -k.aA / k.aB;
    e.b = -k.ag0 / k.aB - (bound > 0 ? s_.u_max : s_.u_min);
    e.direction = bound;
    e.id = first_id + (bound > 0 ? 1 : 2);
    out.push_back(e);
  }
}

void HysteresisCurrentLoop::decide_ideal(const AffineDynamics& plant,
                                         const plant_models::StateVector& B,
                                         const SwitchingLaw& law,
                                         const plant_models::StateVector& x) {
  const double s = law.at(x);
  const double ueq = u_eq(plant, B, law, x);
  const double tolerance = 1e-9 * std::max(1.0, std::abs(law.b));
  if (std::abs(s) <= tolerance && ueq <= s_.u_max && ueq >= s_.u_min) {
    sliding_ = true;
    return;
  }
  sliding_ = false;
  if (std::abs(s) <= tolerance) {
    comparator_ = ueq > s_.u_max ? +1 : -1;  // the surface cannot hold: saturate
  } else {
    comparator_ = s > 0.0 ? +1 : -1;
  }
}

void HysteresisCurrentLoop::on_event(int which, const AffineDynamics& plant,
                                     const plant_models::StateVector& B, const SwitchingLaw& law,
                                     const plant_models::StateVector& x) {
  if (s_.kind != CurrentLoopKind::Ideal) {
    comparator_ = -comparator_;
    return;
  }
  if (!sliding_) {
    // On the surface: slide if u_eq is admissible (1.16).
    const double ueq = u_eq(plant, B, law, x);
    if (ueq <= s_.u_max && ueq >= s_.u_min) {
      sliding_ = true;
    } else {
      comparator_ = ueq > s_.u_max ? +1 : -1;
    }
    return;
  }
  sliding_ = false;
  comparator_ = which == 1 ? +1 : -1;  // u_eq left at u_max (1) or u_min (2)
}

void HysteresisCurrentLoop::on_law_change(const AffineDynamics& plant,
                                          const plant_models::StateVector& B,
                                          const SwitchingLaw& law,
                                          const plant_models::StateVector& x) {
  if (s_.kind == CurrentLoopKind::Digital) {
    return;  // the next sample sees the new law
  }
  if (s_.kind == CurrentLoopKind::Ideal) {
    decide_ideal(plant, B, law, x);
    return;
  }
  const double s = law.at(x);
  if (s >= s_.delta_sh) {
    comparator_ = +1;
  } else if (s <= -s_.delta_sh) {
    comparator_ = -1;
  }
}

}  // namespace slimo::sil
