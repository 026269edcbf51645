// The SIL in lockstep virtual time: the plant and the emulated analog current loop run on
// the exact piecewise-affine trajectory; at every sampling instant k T_E the unmodified
// firmware step (DriveController<HostHal>) reads the quantized encoder counts, and its DAC
// code becomes the analog loop's w_1 after the computation delay (5.7.14.2).
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include "firmware/identification_set.hpp"
#include "parameters/current_loop_choice.hpp"
#include "sil/controller_link.hpp"
#include "sil/metrics.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::sil {

struct HybridSetup {
  plant_models::PlantParameters plant;
  plant_models::Friction friction;           // on the load (rigid: on the motor)
  plant_models::Friction motor_friction;     // two-mass: on the motor side
  std::vector<TimedValue> resistant_torque;  // m_r steps (t, value) on the load; 0 before
  std::vector<TimedValue> setpoints;         // theta_c (or n_c) steps
  // An identification experiment the drive runs from the start instead of following set
  // points; its samples are the result's identification.
  std::optional<firmware::IdentificationSet> identification;
  // The board measures the motor current (a current sense the drive takes at every step and
  // streams while it identifies): each sample carries the mean of i over the T_E before it.
  bool current_sense = false;
  firmware::ParameterSet parameters;
  CurrentLoopSettings loop;
  DacSettings dac;
  double delay = 0.0;  // sampling to DAC update [s]
  // Where within a count each encoder reads the axis' start, [0, 1) counts: a real axis starts
  // anywhere, and the counts' quantization pattern moves with it.
  double motor_encoder_phase = 0.0, load_encoder_phase = 0.0;
  double duration = 1.0;
  std::string progress;  // the command reporting progress on stderr for long runs; empty: none
  TraceRecording recording;
  // How the plant reaches the controller; empty: the firmware called directly.
  std::function<std::unique_ptr<ControllerLink>(const HybridSetup&)> link;
};

// What a digital loop's ADC must serve in a run of the parameter set `p`: the checks of
// parameters/current_loop_choice.hpp, for `loop.digital`.
[[nodiscard]] parameters::AdcSettings adc_settings(const CurrentLoopSettings& loop,
                                                   const firmware::ParameterSet& p);

// The run, its metrics computed as it goes; a RunAborted thrown inside it (by the link or a
// check) ends it early with the metrics of the part that ran.
[[nodiscard]] SimulationResult run_hybrid(const HybridSetup& setup);

}  // namespace slimo::sil
