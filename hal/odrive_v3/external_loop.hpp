// The ODrive's second configuration: the thesis' own architecture (1.6.2, fig. 1.9), the
// board as the digital controller only. The T_E step's w_1 leaves on the DAC (dac.hpp) for an
// external analog hysteresis current loop and its bridge — the bench drive of chapter 5, or
// any analog current amplifier taking a reference voltage — which the drive enables through
// GPIO1 and whose fault output it reads on GPIO2. The board's own power stage stays off
// (EN_GATE low throughout). The encoders, CAN, the watchdog and the parameter set are the
// drive image's.
//
// Voltage at DAC_OUT2 (PA5): 1.65 V + w_1 / full_scale x 1.65 V, w_1 = +-full_scale at the
// rails; the amplifier's own gain maps it to its current. Templates over the register access,
// as every driver of this folder.
#pragma once

#include <algorithm>
#include <cstdint>

#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/axis_bring_up.hpp"
#include "hal/odrive_v3/axis_settings.hpp"
#include "hal/odrive_v3/dac.hpp"
#include "hal/odrive_v3/gpio.hpp"

namespace slimo::hal::odrive_v3 {

// hal::CurrentReferenceOutput: 12-bit signed codes (+-2047, the SIL's DAC) about mid-scale.
template <cortex_m::RegisterBlock R>
class DacCurrentReference {
 public:
  explicit DacCurrentReference(Dac<R>& dac, float full_scale = kDacFullScale)
      : dac_(dac), full_scale_(full_scale) {}
  void write_code(std::int32_t code) { dac_.write_offset_code(std::clamp(code, -kMax, kMax)); }
  [[nodiscard]] std::int32_t max_code() const { return kMax; }
  [[nodiscard]] float full_scale() const { return full_scale_; }

 private:
  static constexpr std::int32_t kMax = 2047;
  Dac<R>& dac_;
  float full_scale_;
};

// hal::BridgeEnable: the external amplifier's enable (GPIO1), never on while the bring-up
// failed.
template <cortex_m::RegisterBlock R>
class AmplifierEnable {
 public:
  AmplifierEnable(GpioPort<R>& port_a, const BringUp& state) : port_a_(port_a), state_(state) {}
  void set_enabled(bool on) {
    on_ = on && state_ == BringUp::Ready;
    port_a_.set(external_loop_pins::kAmplifierEnable, on_);
  }
  [[nodiscard]] bool enabled() const { return on_; }

 private:
  GpioPort<R>& port_a_;
  const BringUp& state_;
  bool on_ = false;
};

// hal::FaultInputs: the amplifier's fault output (GPIO2, pulled up: an open-drain output to
// ground, low on a fault), and whether the board came up.
template <cortex_m::RegisterBlock R>
class AmplifierFault {
 public:
  AmplifierFault(GpioPort<R>& port_a, const BringUp& state) : port_a_(port_a), state_(state) {}
  [[nodiscard]] bool over_current_trip() {
    return !port_a_.read(external_loop_pins::kAmplifierFault);
  }
  [[nodiscard]] bool power_stage_ready() const { return state_ == BringUp::Ready; }

 private:
  GpioPort<R>& port_a_;
  const BringUp& state_;
};

// The clock, every pin of this configuration (EN_GATE and M0's gates low), w_1 at zero on the
// DAC, the encoders.
template <class Parts>
BringUp bring_up_external_loop(Parts& p) {
  const BringUp board = start_board(p, kExternalLoopPins);
  if (board != BringUp::Ready) {
    return board;
  }
  p.dac.start();
  p.motor.start();
  p.load.start();
  return BringUp::Ready;
}

}  // namespace slimo::hal::odrive_v3
