// The hal::DriveHal of the ODrive v3 drive image (drive_main.cpp, slimo-odrive-v3.elf): axis
// M0's hardware behind the firmware's interfaces, on the board's registers.
//  - motor and load encoders: TIM3 and TIM4 in encoder mode (quadrature_encoder.hpp);
//  - the current reference: w_1 handed to the fast current interrupt, the digital sliding
//    mode at the PWM's rate, in the place of the thesis' DAC: forcing the bridge
//    (fast_current_loop.hpp) or selecting a fixed-frequency PWM's duty (pwm_current_loop.hpp);
//  - the bridge: TIM1's main output enable, refused while the bring-up failed;
//  - the fault input: the DRV8301's nFAULT (PD2, low on a trip, its latch released by the
//    drive's clear_faults; its falling edge takes the bridge off at once, fault_interrupt.hpp)
//    or a failed bring-up;
//  - the step timer, the parameter set, the watchdog and the speed inputs: drive_services.hpp.
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "firmware/parameter_set.hpp"
#include "hal/cortex_m/register_block.hpp"
#include "hal/drive_hal.hpp"
#include "hal/odrive_v3/axis_bring_up.hpp"
#include "hal/odrive_v3/bridge_pwm.hpp"
#include "hal/odrive_v3/clock_tree.hpp"
#include "hal/odrive_v3/drive_services.hpp"
#include "hal/odrive_v3/drv8301.hpp"
#include "hal/odrive_v3/fast_current_loop.hpp"
#include "hal/odrive_v3/fault_interrupt.hpp"
#include "hal/odrive_v3/gpio.hpp"
#include "hal/odrive_v3/injected_adc.hpp"
#include "hal/odrive_v3/power_stage.hpp"
#include "hal/odrive_v3/pwm_current_loop.hpp"
#include "hal/odrive_v3/quadrature_encoder.hpp"
#include "hal/odrive_v3/spi.hpp"

namespace slimo::hal::odrive_v3 {

// The fast interrupt the build chose (SLIMO_ODRIVE_PWM_DUTY): the bridge forced by the law, or
// the law selecting a fixed-frequency PWM's duty.
inline constexpr bool kFixedFrequency = kAxis.pwm_duty > 0.0F;
using BoardFastLoop =
    std::conditional_t<kFixedFrequency, PwmCurrentLoop<Mm, Mm>, FastCurrentLoop<Mm, Mm>>;

template <class Loop = BoardFastLoop>  // a template: only the chosen branch is compiled
Loop make_board_fast_loop() {
  if constexpr (std::is_same_v<Loop, PwmCurrentLoop<Mm, Mm>>) {
    return Loop{Mm{adc::kAdc1}, Mm{pwm::kTim1}, kAxis.sensing, pwm_compare(kAxis)};
  } else {
    return Loop{Mm{adc::kAdc1}, Mm{pwm::kTim1}, kAxis.sensing};
  }
}

// The current interrupt's loop, for ADC_IRQHandler (drive_main.cpp).
inline BoardFastLoop* g_fast_loop = nullptr;

// nFAULT's falling edge: the bridge off at once (fault_interrupt.hpp), for EXTI2_IRQHandler.
struct FaultEdge {
  EdgeLatch latch;
  FaultInterrupt<Mm, Mm> line{Mm{exti::kSyscfg}, Mm{exti::kExti}, latch};
  BridgePwm<Mm>* pwm = nullptr;
  void on_interrupt() {
    line.on_interrupt([this] { pwm->set_enabled(false); });
  }
};
inline FaultEdge* g_fault_edge = nullptr;

// The DRV8301 on SPI3, its chip select M0's nSCS (PC13).
struct GateDriverSpi {
  SpiMaster<Mm, GpioPin>* spi;
  std::uint16_t transfer(std::uint16_t out) const { return spi->transfer(out); }
};

// Axis M0's drivers, as bring_up_axis takes them.
struct AxisParts {
  ClockTree<Mm, Mm> clocks{Mm{rcc::kBase}, Mm{flash::kInterface}};
  GpioPort<Mm> port_a{Mm{gpio::kPortA}}, port_b{Mm{gpio::kPortB}}, port_c{Mm{gpio::kPortC}},
      port_d{Mm{gpio::kPortD}};
  BridgePwm<Mm> pwm{Mm{pwm::kTim1}};
  InjectedAdc<Mm, Mm> adc{Mm{adc::kAdc1}, Mm{injected::kCommon}};
  QuadratureEncoder<Mm> motor{Mm{encoder_timer::kTim3}}, load{Mm{encoder_timer::kTim4}};
  SpiMaster<Mm, GpioPin> spi{Mm{spi::kSpi3}, GpioPin{gpio::kPortC, 13}};
  Drv8301<GateDriverSpi> drv{GateDriverSpi{&spi}};
};
using GateDriver = Drv8301<GateDriverSpi>;

// hal::CurrentReferenceOutput: w_1 for the fast interrupt, 16-bit codes over +-4 per-unit.
class DigitalCurrentReference {
 public:
  explicit DigitalCurrentReference(BoardFastLoop& loop) : loop_(loop) {}
  void write_code(std::int32_t code) {
    code_ = std::clamp(code, -kMaxCode, kMaxCode);
    loop_.set_reference(static_cast<float>(code_) * kFullScale / static_cast<float>(kMaxCode));
  }
  [[nodiscard]] std::int32_t max_code() const { return kMaxCode; }
  [[nodiscard]] float full_scale() const { return kFullScale; }

 private:
  static constexpr std::int32_t kMaxCode = 32767;
  static constexpr float kFullScale = 4.0F;
  BoardFastLoop& loop_;
  std::int32_t code_ = 0;
};

class OdriveDriveHal : public DriveServices {
 public:
  OdriveDriveHal() : axis_(bring_up_axis(parts_)) {
    if (axis_.offsets.measured) {
      fast_loop_.set_offsets(axis_.offsets.b, axis_.offsets.c);
    }
    g_fast_loop = &fast_loop_;
    fault_edge_.pwm = &parts_.pwm;
    g_fault_edge = &fault_edge_;
    if (axis_.result == BringUp::Ready) {
      enable_irq(injected::kAdcIrq);  // at priority 0: they preempt the step (drive_main.cpp)
      fault_edge_.line.start();
      enable_irq(exti::kIrq);
    }
  }

  QuadratureEncoder<Mm>& motor_encoder() { return parts_.motor; }
  QuadratureEncoder<Mm>& load_encoder() { return parts_.load; }
  DigitalCurrentReference& current_reference() { return reference_; }
  GatedBridge<Mm>& bridge() { return bridge_; }
  PowerStageFaults<Mm, GateDriver>& fault_inputs() { return faults_; }
  // hal::CurrentSense: the fast interrupt's samples of the motor current, their mean per step.
  BoardFastLoop& current_sense() { return fast_loop_; }

  // hal/cortex_m/drive_loop.hpp: a valid parameter set arrived (the bridge is off).
  void on_parameters(const firmware::ParameterSet& p) {
    fast_loop_.set_gain(p.gains.k_i);
    start_watchdog();
  }

  [[nodiscard]] const AxisState& bring_up() const { return axis_; }

 private:
  AxisParts parts_;
  AxisState axis_;
  FaultEdge fault_edge_;
  BoardFastLoop fast_loop_ = make_board_fast_loop();
  DigitalCurrentReference reference_{fast_loop_};
  GatedBridge<Mm> bridge_{parts_.pwm, axis_.result};
  PowerStageFaults<Mm, GateDriver> faults_{parts_.port_d, parts_.drv, axis_.result,
                                           &fault_edge_.latch};
};

static_assert(DriveHal<OdriveDriveHal>);

}  // namespace slimo::hal::odrive_v3
