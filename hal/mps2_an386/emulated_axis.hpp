// A motor on the board, emulated: the AN386 has no power stage and no encoder inputs, so the
// emulated-axis image (emulated_axis_main.cpp) drives this rigid axis instead, to show on this
// machine what a drive on its own axis does (`slimo identify --bus B` without --sil). An ideal
// current loop: the current is w_1 / k_i while the bridge is enabled, 0 while it is inhibited
// (the machine coasts). The mechanics, integrated exactly over the board's own time (TIMER1)
// between the drive's reads and writes, the current constant in between:
//   T_m dn/dt = phi i  (5.48, no friction, no load),   dtheta/dt = n / T_theta  (5.49),
// with the bench's T_theta, phi and encoder (N_cap counts per nominal displacement, 5.16), and
// T_m = 0.5 s. The motor's and the load's encoders read the same shaft.
#pragma once

#include <cmath>
#include <cstdint>

#include "hal/mps2_an386/board_timers.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::hal::mps2_an386 {

class EmulatedAxis {
 public:
  static constexpr float kT_m = 0.5F;           // s
  static constexpr float kT_theta = 6.316e-3F;  // s, the bench's (5.15)
  static constexpr float kPhi = 1.0F;
  static constexpr float kN_cap = 1440.0F;  // counts per nominal displacement
  static constexpr float kK_i = 1.0F;       // the current sensor's gain: w_1 = k_i i

  explicit EmulatedAxis(StepTimer& clock) : clock_(clock) {}

  // The encoder's counter: floor(theta N_cap), wrapping like a hardware counter.
  std::uint32_t counts() {
    advance();
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(theta_ * kN_cap)));
  }
  // The current from now on: w_1 / k_i through an enabled bridge, else 0.
  void drive(float w_1, bool bridge_on) {
    advance();
    current_ = bridge_on ? w_1 / kK_i : 0.0F;
  }

 private:
  void advance() {
    const std::uint32_t now = clock_.now_ticks();
    const float dt =
        static_cast<float>(now - last_) / static_cast<float>(clock_.ticks_per_second());
    last_ = now;
    const float acceleration = kPhi * current_ / kT_m;
    theta_ += (n_ * dt + 0.5F * acceleration * dt * dt) / kT_theta;
    n_ += acceleration * dt;
  }

  StepTimer& clock_;
  std::uint32_t last_ = 0;  // TIMER1 at the last advance (it starts at 0 with the board)
  float theta_ = 0.0F, n_ = 0.0F, current_ = 0.0F;
};

// The parts the drive reads and writes, each a view of the axis.
struct EmulatedEncoder {
  EmulatedAxis& axis;
  [[nodiscard]] std::uint32_t read_counts() const { return axis.counts(); }
};

struct EmulatedCurrentReference {
  EmulatedAxis& axis;
  sil_bridge::CurrentReference dac;  // the bench's 12-bit signed DAC
  bool bridge_on = false;
  void write_code(std::int32_t c) {
    dac.write_code(c);
    axis.drive(dac.value(), bridge_on);
  }
  [[nodiscard]] std::int32_t max_code() const { return dac.max_code(); }
  [[nodiscard]] float full_scale() const { return dac.full_scale(); }
};

struct EmulatedBridge {
  EmulatedCurrentReference& reference;
  void set_enabled(bool on) {
    reference.bridge_on = on;
    reference.axis.drive(reference.dac.value(), on);
  }
  [[nodiscard]] bool enabled() const { return reference.bridge_on; }
};

}  // namespace slimo::hal::mps2_an386
