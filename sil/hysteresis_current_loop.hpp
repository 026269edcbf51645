// The emulated analog board: the switching law s, the comparator with hysteresis and the
// two-state bridge (thesis 1.6.2, 5.2.2 eq. 5.6), in three variants, and the fully digital
// sliding mode of a board without the analog loop (thesis 1.6.4's perspective).
//
//   real   s >= +Delta_sh -> u = u_max; s <= -Delta_sh -> u = u_min; in between: unchanged.
//   pwm    the thesis bench drive: the comparator selects +-96 % duty of an asynchronous
//          19.6 kHz PWM (1.6.3); the bridge switches at the PWM edges.
//   ideal  infinite switching frequency: on s = 0 the loop slides with u = u_eq as long as
//          u_min <= u_eq <= u_max (1.15-1.17), and leaves sliding mode when u_eq reaches a
//          bound or the reference jumps; out of sliding mode u = u_max for s > 0, u_min else.
//   digital the law of `real` on samples, the firmware's (firmware/digital_current_loop.hpp):
//          an ADC of adc_bits over +-adc_full_scale reads i at t_k = (k + sample_phase) /
//          sample_rate; after adc_delay (conversion and interrupt) the bridge takes u_max if
//          the sampled s >= +Delta_sh, u_min if <= -Delta_sh, else keeps its state. The bridge
//          changes at most once a sample: f_c <= sample_rate / 2.
//          With `pwm`, the thesis bench's fixed-frequency drive (1.6.3) on samples: a
//          centre-aligned PWM whose updates come at sample_rate (the carrier at half of it,
//          its bottom at the even updates) has the duty (1 + c pwm_duty) / 2 at u_max, c = +-1
//          the law's last level; the current is sampled once a carrier period, at the
//          update in the middle of the longer pulse (the bottom for c = +1, the top for -1),
//          and the level decided there takes effect at the next update (the timer's preload).
//
// The switching law is an affine function of the state, s = a x + b: w_1 - k_i i for the
// hybrid controller (w_1 from the DAC), the whole -k^T x + k_w w of the continuous one. The
// plant is dx/dt = A x + g0 + B u.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "plant_models/exact_propagation.hpp"
#include "sil/floor_exact.hpp"

namespace slimo::sil {

enum class CurrentLoopKind { Real, Pwm, Ideal, Digital };

struct SwitchingLaw {
  plant_models::StateRow a;
  double b = 0.0;
  [[nodiscard]] double at(const plant_models::StateVector& x) const {
    double s = b;  // a plain loop: Eigen's dot of a dynamic size pays its alignment logic
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      s += a(i) * x(i);
    }
    return s;
  }
};

// The digital loop's sampling (CurrentLoopKind::Digital).
struct DigitalCurrentLoop {
  double sample_rate = 40e3;    // Hz: the fast interrupt, one ADC conversion each
  int adc_bits = 12;            // codes -2^(bits-1) .. 2^(bits-1) - 1
  double adc_full_scale = 4.0;  // per-unit current at the largest code
  double adc_delay = 2e-6;      // s: the sample to the bridge's new state, below 1 / sample_rate
  double sample_phase = 0.37;   // samples at t = 0 of a period (asynchronous to T_E)
  bool pwm = false;             // the law selects a fixed-frequency PWM's duty (digital-pwm)
  // The ADC's code of the current i: rounded to its step, clamped to its codes; its reading.
  [[nodiscard]] std::int32_t code(double i) const;
  [[nodiscard]] double reading(double i) const;
  [[nodiscard]] double step() const;  // per-unit current per code
};

struct CurrentLoopSettings {
  CurrentLoopKind kind = CurrentLoopKind::Real;
  double delta_sh = 0.1;
  double u_max = 1.0;
  double u_min = -1.0;
  double pwm_frequency = 19.6e3;  // Hz (1.6.3)
  double pwm_duty = 0.96;         // |duty| selected by the comparator
  double pwm_phase = 0.37;        // carrier phase at t = 0 (asynchronous to T_E)
  DigitalCurrentLoop digital;
};

class HysteresisCurrentLoop {
 public:
  explicit HysteresisCurrentLoop(const CurrentLoopSettings& s) : s_(s) {}

  // The dynamics the plant follows now, from its u = 0 dynamics and input vector B.
  [[nodiscard]] plant_models::AffineDynamics dynamics(const plant_models::AffineDynamics& plant,
                                                      const plant_models::StateVector& B,
                                                      const SwitchingLaw& law, double t) const;
  // The state events of the loop (ids from first_id).
  void events(const plant_models::AffineDynamics& plant, const plant_models::StateVector& B,
              const SwitchingLaw& law, int first_id,
              std::vector<plant_models::LinearEvent>& out) const;
  // Applies event `which` (0 .. events-1 of events()) at state x.
  void on_event(int which, const plant_models::AffineDynamics& plant,
                const plant_models::StateVector& B, const SwitchingLaw& law,
                const plant_models::StateVector& x);
  // The switching law changed discontinuously (a new w_1, a limiter change): re-decide.
  void on_law_change(const plant_models::AffineDynamics& plant, const plant_models::StateVector& B,
                     const SwitchingLaw& law, const plant_models::StateVector& x);

  // The loop's own time events: the next time > t a PWM edge or a digital sample or decision
  // falls (infinity for real/ideal).
  [[nodiscard]] double next_edge(double t) const;
  // At a time event t of next_edge: a digital sample is taken or its decision applied.
  // Whether the bridge level changed.
  bool on_time(double t, const SwitchingLaw& law, const plant_models::StateVector& x);

  // The bridge voltage (the equivalent one while sliding).
  [[nodiscard]] double u(const plant_models::AffineDynamics& plant,
                         const plant_models::StateVector& B, const SwitchingLaw& law,
                         const plant_models::StateVector& x, double t) const {
    return sliding_ ? u_eq(plant, B, law, x) : level(t);
  }
  [[nodiscard]] double u_eq(const plant_models::AffineDynamics& plant,
                            const plant_models::StateVector& B, const SwitchingLaw& law,
                            const plant_models::StateVector& x) const;
  [[nodiscard]] bool sliding() const { return sliding_; }
  [[nodiscard]] int comparator() const { return comparator_; }  // +1 or -1
  [[nodiscard]] const CurrentLoopSettings& settings() const { return s_; }
  // Whether the bridge switches at time events of its own (a PWM's edges).
  [[nodiscard]] bool pwm_edges() const { return s_.kind == CurrentLoopKind::Pwm || digital_pwm(); }

 private:
  [[nodiscard]] bool digital_pwm() const {
    return s_.kind == CurrentLoopKind::Digital && s_.digital.pwm;
  }
  // The digital PWM's position in its carrier period, [0, 1) from a bottom (even update).
  [[nodiscard]] double carrier_phase(double t) const {
    const double periods = 0.5 * (t * s_.digital.sample_rate - s_.digital.sample_phase);
    return periods - floor_exact(periods);
  }
  // The bridge level of the real and pwm variants; inline, as a run asks for it at every
  // switching.
  [[nodiscard]] double level(double t) const {
    if (digital_pwm()) {  // u_max within (1 + c d) / 4 of a period around each bottom
      const double half_high = 0.25 * (1.0 + comparator_ * s_.pwm_duty);
      const double phase = carrier_phase(t);
      return phase < half_high || phase >= 1.0 - half_high ? s_.u_max : s_.u_min;
    }
    if (s_.kind != CurrentLoopKind::Pwm) {
      return comparator_ > 0 ? s_.u_max : s_.u_min;
    }
    const double duty_high = 0.5 * (1.0 + comparator_ * s_.pwm_duty);  // fraction at u_max
    // The carrier's phase in [0, 1), exactly (the fraction of a double is one), as next_edge
    // reads it: a tenth of fmod's cost, on every edge.
    const double cycles = t * s_.pwm_frequency + s_.pwm_phase;
    const double phase = cycles - floor_exact(cycles);
    return phase < duty_high ? s_.u_max : s_.u_min;
  }
  void decide_ideal(const plant_models::AffineDynamics& plant, const plant_models::StateVector& B,
                    const SwitchingLaw& law, const plant_models::StateVector& x);
  CurrentLoopSettings s_;
  // The digital loop's next sample and its pending decision (0: keep the bridge's state).
  void take_sample(double t, const SwitchingLaw& law, const plant_models::StateVector& x);
  void pwm_update(const SwitchingLaw& law, const plant_models::StateVector& x);
  [[nodiscard]] double next_pwm_edge(double t) const;
  [[nodiscard]] double sample_time(long k) const {
    return (static_cast<double>(k) + s_.digital.sample_phase) / s_.digital.sample_rate;
  }
  int comparator_ = +1;  // +1: u_max (or +duty), -1: u_min (or -duty)
  bool sliding_ = false;
  long sample_ = 0;
  double next_sample_ = sample_time(0);
  double decision_time_ = std::numeric_limits<double>::infinity();
  int decision_ = 0;
};

}  // namespace slimo::sil
