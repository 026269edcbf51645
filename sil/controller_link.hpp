// How the SIL's plant reaches the controller at each sampling instant: the sensors' readings
// go in, the DAC code, the bridge enable and the controller's signals for the trace come
// out. The direct link calls the firmware in-process; the CAN link (sil/bus_link.hpp)
// sends the SIL bridge frames over a bus to a controller node.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "firmware/protocol/protocol_tables.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/supervisor.hpp"

namespace slimo::sil {

struct HybridSetup;

struct SensorReadings {
  std::uint32_t motor_counts = 0, load_counts = 0;  // wrapping encoder counters
  float n_M = 0.0F, n_L = 0.0F;                     // speed sensors (the sampled true speeds)
  // The current sense: the mean of i over the T_E before the sample, when the run measures it
  // (current_samples > 0: the SIL's exact integral counts as one sample).
  double current_mean = 0.0;
  std::uint16_t current_samples = 0;
};

// What an identifying drive streams at a step (its IdentificationSample frame).
struct IdentificationReading {
  std::uint8_t sequence = 0;                        // the step of the experiment, mod 256
  std::uint32_t motor_counts = 0, load_counts = 0;  // the encoder counters' low 20 bits
  double w1 = 0.0;                                  // what its DAC outputs until the next step
  // The board's measured current over the T_E before the step (IdentificationCurrent), when it
  // measures one.
  std::optional<double> current;
};

// The low bits of an encoder counter an IdentificationSample carries.
inline constexpr auto kIdentificationCountsMask =
    static_cast<std::uint32_t>(firmware::protocol::kIdentificationSampleSignals
                                   [firmware::protocol::signal::IdentificationSample::motor_counts]
                                       .raw_max);

// The reading an IdentificationSample carries, by the firmware's codec.
[[nodiscard]] IdentificationReading identification_reading(
    const firmware::protocol::DecodedFrame& sample);
// The measured current of an IdentificationCurrent frame, into the reading of the sample it
// follows (the same sequence); false, the reading unchanged, when it follows another.
bool attach_current(IdentificationReading& r, const firmware::protocol::DecodedFrame& current);

struct ControllerOutputs {
  std::int32_t dac_code = 0;
  bool bridge_enabled = false;
  // For the trace: the reference in force, the limiters' inputs and outputs, the integrator.
  double reference = 0.0, e_n = 0.0, w_n = 0.0, e_1 = 0.0, x_R = 0.0;
  bool speed_limited = false, current_limited = false;
  // The supervisor's state and latched fault (the verdict of the run).
  firmware::DriveState state = firmware::DriveState::Disabled;
  firmware::FaultCode fault = firmware::FaultCode::None;
  // An identification experiment's sample of this step, while the drive is IDENTIFYING.
  std::optional<IdentificationReading> identification;
};

class ControllerLink {
 public:
  ControllerLink() = default;
  ControllerLink(const ControllerLink&) = delete;
  ControllerLink& operator=(const ControllerLink&) = delete;
  virtual ~ControllerLink() = default;
  // The controller's step at the sampling instant t [s].
  virtual ControllerOutputs step(double t, const SensorReadings& in) = 0;
};

// The firmware (DriveController<HostHal>) called directly: parameters loaded, enabled, the
// set points queued with their times, the identification experiment started if one is set.
[[nodiscard]] std::unique_ptr<ControllerLink> direct_link(const HybridSetup& setup);

}  // namespace slimo::sil
