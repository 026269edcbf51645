// The power stage as the drive sees it (drive_hal.hpp), on axis M0's bring-up
// (axis_bring_up.hpp): the bridge's enable, refused while the bring-up failed, and the fault
// inputs: the DRV8301's nFAULT, and whether the bring-up succeeded. Templates over the register
// access (hal/cortex_m/register_block.hpp).
#pragma once

#include <cstdint>

#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/axis_bring_up.hpp"
#include "hal/odrive_v3/bridge_pwm.hpp"
#include "hal/odrive_v3/drv8301.hpp"
#include "hal/odrive_v3/fault_interrupt.hpp"
#include "hal/odrive_v3/gpio.hpp"

namespace slimo::hal::odrive_v3 {

// hal::BridgeEnable: TIM1's MOE, never on while the bring-up failed.
template <cortex_m::RegisterBlock R>
class GatedBridge {
 public:
  GatedBridge(BridgePwm<R>& pwm, const BringUp& state) : pwm_(pwm), state_(state) {}
  void set_enabled(bool on) { pwm_.set_enabled(on && state_ == BringUp::Ready); }
  [[nodiscard]] bool enabled() { return pwm_.enabled(); }

 private:
  BridgePwm<R>& pwm_;
  const BringUp& state_;
};

// hal::FaultInputs: nFAULT (PD2) low, the DRV8301's trip; whether the power stage came up (a
// failed bring-up latches PowerStageNotReady, not a trip); and the DRV8301's own latch, which
// holds nFAULT low until GATE_RESET (its latch-off over-current mode, drv8301.hpp): the drive's
// clear_faults releases it, and nFAULT then says whether the cause is gone.
template <cortex_m::RegisterBlock R, class GateDriver>
class PowerStageFaults {
 public:
  static constexpr std::uint32_t kNFaultPin = 2;
  // `edge`: nFAULT's interrupt latch (fault_interrupt.hpp), none where it is not taken.
  PowerStageFaults(GpioPort<R>& port_d, GateDriver& drv, const BringUp& state,
                   EdgeLatch* edge = nullptr, const Drv8301Settings& settings = kAxis.gate_driver)
      : port_d_(port_d), drv_(drv), state_(state), edge_(edge), settings_(settings) {}
  [[nodiscard]] bool over_current_trip() {
    return !port_d_.read(kNFaultPin) || (edge_ != nullptr && edge_->fell);
  }
  [[nodiscard]] bool power_stage_ready() const { return state_ == BringUp::Ready; }
  void clear_latched_trip() {
    if (power_stage_ready()) {
      drv_.reset_faults(settings_);
    }
    if (edge_ != nullptr) {
      edge_->fell = false;  // nFAULT itself says whether the cause is gone
    }
  }

 private:
  GpioPort<R>& port_d_;
  GateDriver& drv_;
  const BringUp& state_;
  EdgeLatch* edge_;
  Drv8301Settings settings_;
};

}  // namespace slimo::hal::odrive_v3
