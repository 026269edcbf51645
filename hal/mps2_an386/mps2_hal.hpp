// The hal::DriveHal types of the mps2-an386, one per main loop. The FPGA board has no encoder
// interface, current DAC, power bridge or power-stage fault input; what it does have (TIMER1,
// RAM that survives a reset) both types share:
//  - Mps2SilBridgeHal (sil_bridge_main.cpp, the PIL image): the SIL bridge's parts stand in
//    for the missing hardware (hal/cortex_m/sil_bridge_hal.hpp).
//  - Mps2DriveHal (drive_main.cpp, the plain drive image): the board's own inputs, which on
//    this board read what a motor at rest would give, and its DAC and enable, held in memory
//    where a real board writes a DAC register and a gate-driver pin.
//  - Mps2EmulatedAxisHal (emulated_axis_main.cpp, the emulated-axis image): the plain drive
//    on an emulated rigid axis (emulated_axis.hpp) that its DAC and enable drive and its
//    encoders read, for tests of a drive on its own axis.
// The step is timed by TIMER1 and the parameter "NVM" is RAM that survives a reset (.noinit),
// as the board has no flash to write.
#pragma once

#include <cstdint>

#include "hal/cortex_m/sil_bridge_hal.hpp"
#include "hal/drive_hal.hpp"
#include "hal/mps2_an386/board_timers.hpp"
#include "hal/mps2_an386/emulated_axis.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::hal::mps2_an386 {

// The parts both HALs have: the fault input, the step timer (TIMER1), the parameter storage.
using Mps2BoardParts = cortex_m::BoardParts<StepTimer>;
using Mps2SilBridgeHal = cortex_m::SilBridgeHal<StepTimer>;

static_assert(sil_bridge::BridgedHal<Mps2SilBridgeHal>);

// An encoder input of this board, which has none: what a quadrature counter reads while its
// shaft is at rest, the same count at every step (a real board reads its encoder timer here).
struct EncoderAtRest {
  [[nodiscard]] std::uint32_t read_counts() const { return 0; }
};

// A speed input of this board, which has no tachometer: at rest it reads zero.
struct SpeedSensorAtRest {
  [[nodiscard]] float read_speed() const { return 0.0F; }
};

class Mps2DriveHal : public Mps2BoardParts {
 public:
  EncoderAtRest& motor_encoder() { return motor; }
  EncoderAtRest& load_encoder() { return load; }
  // The 12-bit signed code and the enable are held as the bridge's parts hold them: the
  // drive writes them each step as it would write a DAC and a gate-driver enable.
  sil_bridge::CurrentReference& current_reference() { return dac; }
  sil_bridge::Bridge& bridge() { return power; }
  SpeedSensorAtRest& motor_speed_sensor() { return motor_speed; }
  SpeedSensorAtRest& load_speed_sensor() { return load_speed; }

  EncoderAtRest motor, load;
  sil_bridge::CurrentReference dac;
  sil_bridge::Bridge power;
  SpeedSensorAtRest motor_speed, load_speed;
};

static_assert(DriveHal<Mps2DriveHal>);

class Mps2EmulatedAxisHal : public Mps2BoardParts {
 public:
  EmulatedEncoder& motor_encoder() { return motor; }
  EmulatedEncoder& load_encoder() { return load; }  // the same shaft: a rigid axis
  EmulatedCurrentReference& current_reference() { return dac; }
  EmulatedBridge& bridge() { return power; }
  SpeedSensorAtRest& motor_speed_sensor() { return motor_speed; }  // no tachometer
  SpeedSensorAtRest& load_speed_sensor() { return load_speed; }

  EmulatedAxis axis{clock};
  EmulatedEncoder motor{axis}, load{axis};
  EmulatedCurrentReference dac{axis, {}};
  EmulatedBridge power{dac};
  SpeedSensorAtRest motor_speed, load_speed;
};

static_assert(DriveHal<Mps2EmulatedAxisHal>);

}  // namespace slimo::hal::mps2_an386
