// The parts of a board in a SIL-bridge image, for any Cortex-M4F board: the SIL bridge's
// parts stand in for the encoders, the DAC and the bridge (hal/sil_bridge_io.hpp: the plant's
// SilSample frames set the counters, its SilDac answers carry the DAC code and the enable
// back), the board's step timer times the step, and the parameter "NVM" is RAM kept across a
// reset. No power stage: nothing trips. The DAC is the bench's: 12 bits signed, full scale
// 1.25 (the SIL's default; `slimo pil` refuses a scenario with another).
#pragma once

#include "hal/cortex_m/retained_storage.hpp"
#include "hal/drive_hal.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::hal::cortex_m {

struct NoFaultInputs {  // no power stage: nothing trips
  [[nodiscard]] bool over_current_trip() const { return false; }
};

// The fault input, the step timer and the parameter storage of a board without a power
// stage or flash to write.
template <class Timer>
struct BoardParts {
  NoFaultInputs& fault_inputs() { return faults; }
  Timer& timer() { return clock; }
  RetainedStorage& parameter_storage() { return nvm; }

  NoFaultInputs faults;
  Timer clock;
  RetainedStorage nvm;
};

template <class Timer>
class SilBridgeHal : public BoardParts<Timer> {
 public:
  sil_bridge::Encoder& motor_encoder() { return motor; }
  sil_bridge::Encoder& load_encoder() { return load; }
  sil_bridge::CurrentReference& current_reference() { return dac; }
  sil_bridge::Bridge& bridge() { return power; }
  sil_bridge::SpeedInput& motor_speed_sensor() { return motor_speed; }
  sil_bridge::SpeedInput& load_speed_sensor() { return load_speed; }
  sil_bridge::CurrentInput& current_sense() { return current; }

  sil_bridge::Encoder motor, load;
  sil_bridge::CurrentReference dac;
  sil_bridge::Bridge power;
  sil_bridge::SpeedInput motor_speed, load_speed;
  sil_bridge::CurrentInput current;
};

}  // namespace slimo::hal::cortex_m
