// The excitation of an identification experiment (identification_set.hpp), one T_E step at a
// time: the open-loop part (square wave, PRBS or chirp) plus the centring loop around the
// start position. Float32, no heap, a bounded amount of work per step.
#pragma once

#include <cstdint>

#include "firmware/identification_set.hpp"

namespace slimo::firmware {

class IdentificationExcitation {
 public:
  // The experiment starts at the next step, the motor at theta_0.
  void start(const IdentificationSet& s, float T_E, float theta_0);
  // w_1 for the step (before the current limit), from the motor's position theta_M and its
  // speed n_M; advances the experiment by one step.
  [[nodiscard]] float step(float theta_M, float n_M);
  // Every step of the duration has been output.
  [[nodiscard]] bool finished() const { return step_ >= steps_; }
  [[nodiscard]] const IdentificationSet& set() const { return set_; }

 private:
  [[nodiscard]] float open_loop();
  // The PRBS bit: a maximum-length sequence of an 11-bit Fibonacci register (x^11 + x^9 + 1,
  // period 2047 bits), started from all ones.
  [[nodiscard]] bool prbs_bit() const { return (register_ & 1U) != 0; }
  void shift_register();

  IdentificationSet set_{};
  float T_E_ = 0.0F;
  float theta_0_ = 0.0F;
  std::uint32_t step_ = 0;
  std::uint32_t steps_ = 0;         // the duration in steps
  std::uint32_t period_steps_ = 1;  // the square wave's half period, or a PRBS bit
  std::uint32_t register_ = 0x7FFU;
  float phase_ = 0.0F;  // chirp, in [0, 2 pi)
};

}  // namespace slimo::firmware
