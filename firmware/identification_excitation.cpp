#include "firmware/identification_excitation.hpp"

#include <cmath>

namespace slimo::firmware {

namespace {
constexpr float kTwoPi = 6.2831853F;

std::uint32_t steps_of(float seconds, float T_E) {
  const float n = std::round(seconds / T_E);
  return n < 1.0F ? 1U : static_cast<std::uint32_t>(n);
}
}  // namespace

void IdentificationExcitation::start(const IdentificationSet& s, float T_E, float theta_0) {
  set_ = s;
  T_E_ = T_E;
  theta_0_ = theta_0;
  step_ = 0;
  steps_ = steps_of(s.duration, T_E);
  // A square wave of period P changes sign every P / 2; a PRBS bit lasts P.
  period_steps_ = steps_of(s.kind == ExcitationKind::Steps ? 0.5F * s.period : s.period, T_E);
  register_ = 0x7FFU;
  phase_ = 0.0F;
}

void IdentificationExcitation::shift_register() {
  const std::uint32_t feedback = ((register_ >> 10U) ^ (register_ >> 8U)) & 1U;  // taps 11, 9
  register_ = ((register_ << 1U) | feedback) & 0x7FFU;
}

float IdentificationExcitation::open_loop() {
  const float a = set_.amplitude;
  switch (set_.kind) {
    case ExcitationKind::Steps:
      return (step_ / period_steps_) % 2U == 0U ? a : -a;
    case ExcitationKind::Prbs: {
      const float w = prbs_bit() ? a : -a;
      if ((step_ + 1U) % period_steps_ == 0U) {
        shift_register();
      }
      return w;
    }
    case ExcitationKind::Chirp: {
      const float w = a * std::sin(phase_);
      // f(t) swept linearly over the duration; the phase is its integral, kept in [0, 2 pi).
      const float progress = static_cast<float>(step_) / static_cast<float>(steps_);
      const float f = set_.f_start + (set_.f_end - set_.f_start) * progress;
      phase_ += kTwoPi * f * T_E_;
      if (phase_ >= kTwoPi) {
        phase_ -= kTwoPi;  // f T_E <= 1/2: at most one turn per step
      }
      return w;
    }
  }
  return 0.0F;  // validate() admits no other kind
}

float IdentificationExcitation::step(float theta_M, float n_M) {
  const float w = open_loop() - set_.k_p * (theta_M - theta_0_) - set_.k_d * n_M;
  ++step_;
  return w;
}

}  // namespace slimo::firmware
