// The hal::DriveHal of the ODrive v3's second configuration (external_loop_main.cpp,
// slimo-odrive-v3-external-loop.elf; external_loop.hpp): the encoders on TIM3 and TIM4, w_1 on
// DAC channel 2 for an external analog current loop, that loop's enable and fault on GPIO1 and
// GPIO2, the board's own power stage off; the step timer, the parameter set, the watchdog and
// the speed inputs as in the drive image (drive_services.hpp).
#pragma once

#include "firmware/parameter_set.hpp"
#include "hal/drive_hal.hpp"
#include "hal/odrive_v3/clock_tree.hpp"
#include "hal/odrive_v3/dac.hpp"
#include "hal/odrive_v3/drive_services.hpp"
#include "hal/odrive_v3/external_loop.hpp"
#include "hal/odrive_v3/gpio.hpp"
#include "hal/odrive_v3/quadrature_encoder.hpp"

namespace slimo::hal::odrive_v3 {

// What bring_up_external_loop takes.
struct ExternalLoopParts {
  ClockTree<Mm, Mm> clocks{Mm{rcc::kBase}, Mm{flash::kInterface}};
  GpioPort<Mm> port_a{Mm{gpio::kPortA}}, port_b{Mm{gpio::kPortB}}, port_c{Mm{gpio::kPortC}},
      port_d{Mm{gpio::kPortD}};
  Dac<Mm> dac{Mm{dac::kDac}, DacChannel::Pa5};
  QuadratureEncoder<Mm> motor{Mm{encoder_timer::kTim3}}, load{Mm{encoder_timer::kTim4}};
};

class OdriveExternalLoopHal : public DriveServices {
 public:
  OdriveExternalLoopHal() : state_(bring_up_external_loop(parts_)) {}

  QuadratureEncoder<Mm>& motor_encoder() { return parts_.motor; }
  QuadratureEncoder<Mm>& load_encoder() { return parts_.load; }
  DacCurrentReference<Mm>& current_reference() { return reference_; }
  AmplifierEnable<Mm>& bridge() { return enable_; }
  AmplifierFault<Mm>& fault_inputs() { return fault_; }

  // hal/cortex_m/drive_loop.hpp: a valid parameter set arrived.
  void on_parameters(const firmware::ParameterSet& /*set*/) { start_watchdog(); }

  [[nodiscard]] BringUp bring_up() const { return state_; }

 private:
  ExternalLoopParts parts_;
  BringUp state_;
  DacCurrentReference<Mm> reference_{parts_.dac};
  AmplifierEnable<Mm> enable_{parts_.port_a, state_};
  AmplifierFault<Mm> fault_{parts_.port_a, state_};
};

static_assert(DriveHal<OdriveExternalLoopHal>);

}  // namespace slimo::hal::odrive_v3
