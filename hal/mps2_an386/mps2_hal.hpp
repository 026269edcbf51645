// hal::DriveHal for the mps2-an386 in a processor-in-the-loop run. The FPGA board has no
// encoder interface, current DAC or power bridge, so the SIL bridge's parts stand in for
// them (hal/sil_bridge_io.hpp): the plant's SilSample frames set the counters and its SilDac
// answers carry the DAC code and bridge enable back. The DAC is the bench's: 12 bits signed,
// full scale 1.25 (the SIL's default; `slimo pil` refuses a scenario with another). The step is
// timed by TIMER1 and the parameter "NVM" is RAM that survives a reset (.noinit), as the board has
// no flash to write.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "hal/drive_hal.hpp"
#include "hal/mps2_an386/board_timers.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::hal::mps2_an386 {

struct NoFaultInputs {  // no power stage: nothing trips
  [[nodiscard]] bool over_current_trip() const { return false; }
};

// A parameter blob kept in RAM across resets (the set's magic and CRC reject garbage).
class RetainedStorage {
 public:
  bool write(std::span<const std::byte> in);
  std::size_t read(std::span<std::byte> out) const;
};

class Mps2Hal {
 public:
  sil_bridge::Encoder& motor_encoder() { return motor; }
  sil_bridge::Encoder& load_encoder() { return load; }
  sil_bridge::CurrentReference& current_reference() { return dac; }
  sil_bridge::Bridge& bridge() { return power; }
  NoFaultInputs& fault_inputs() { return faults; }
  StepTimer& timer() { return clock; }
  RetainedStorage& parameter_storage() { return nvm; }
  sil_bridge::SpeedInput& motor_speed_sensor() { return motor_speed; }
  sil_bridge::SpeedInput& load_speed_sensor() { return load_speed; }

  sil_bridge::Encoder motor, load;
  sil_bridge::CurrentReference dac;
  sil_bridge::Bridge power;
  NoFaultInputs faults;
  StepTimer clock;
  RetainedStorage nvm;
  sil_bridge::SpeedInput motor_speed, load_speed;
};

static_assert(sil_bridge::BridgedHal<Mps2Hal>);

}  // namespace slimo::hal::mps2_an386
