#include "cli/drive_experiment.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "can/drive_requests.hpp"
#include "cli/drive_session.hpp"
#include "firmware/parameter_validation.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/supervisor.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"

namespace slimo::cli {

namespace {

namespace fw = firmware::protocol;

// The set the drive runs the experiment with and the plant its known side comes from:
// --params' (downloaded to the drive, as to a bare drive), else the set the drive holds (its
// electrical side then --plant/--set's, said).
identification::KnownDrive drive_set(const IdentifyOptions& o, can::CanBus& bus,
                                     const can::RequestSettings& requests,
                                     std::vector<std::string>& warnings) {
  if (!o.params.empty()) {
    const parameters::ParameterFile file = parameters::read_parameter_file(o.params);
    const firmware::ParameterSet set = parameters::to_valid_firmware(file, o.params);
    can::download_parameters(bus, requests, set, {});
    return {file.plant, set};
  }
  const firmware::ParameterSet held = can::read_parameters(bus, requests, 0, {});
  if (const auto v = firmware::validate(held); !v.ok()) {
    throw std::runtime_error(fmt::format(
        "the drive (node {}) on {} holds no valid parameter set ({}): give --params FILE, "
        "the set to run the experiment with",
        o.node, o.bus, name_of(v.error)));
  }
  plant_models::PlantParameters plant = known_plant(o);
  plant.N_cap = static_cast<double>(held.N_cap);  // what the drive's set says of its encoders
  plant.T_theta = static_cast<double>(held.T_theta);
  warnings.push_back(fmt::format(
      "the current's model takes the bridge and the winding (r_a, T_a, u_max) of the plant {}: "
      "the drive's parameter set does not hold them; give --params FILE, the set with its plant",
      plant.preset));
  return {plant, held};
}

// The samples the drive streams, in order, until there are `count`; throws ExperimentFailed
// when its heartbeat says it faulted, or when it falls silent for `quiet`.
std::vector<std::pair<double, sil::IdentificationReading>> collect_samples(
    DriveSession& session, std::size_t count, double T_E, std::chrono::milliseconds quiet) {
  namespace H = fw::signal::Heartbeat;
  std::vector<std::pair<double, sil::IdentificationReading>> samples;
  samples.reserve(count);
  // A drive that measures its current follows each sample with its IdentificationCurrent:
  // the last sample's is awaited too (it is the last interval's current).
  const auto awaiting_current = [&] {
    return samples.size() >= 2 && samples[samples.size() - 2].second.current &&
           !samples.back().second.current;
  };
  while (samples.size() < count || awaiting_current()) {
    const fw::DecodedFrame d = session.next(
        quiet, fmt::format("after {} of the experiment's {} samples", samples.size(), count));
    const auto c = static_cast<fw::Command>(d.message->command);
    if (c == fw::Command::IdentificationSample) {
      if (samples.size() == count) {
        break;  // the next experiment's, or a repeat: the last current was not sent
      }
      // The time of a sample is its step's (T_E apart): a bus' arrival times are not the
      // drive's clock.
      samples.push_back(
          {static_cast<double>(samples.size()) * T_E, sil::identification_reading(d)});
    } else if (c == fw::Command::IdentificationCurrent && !samples.empty()) {
      (void)sil::attach_current(samples.back().second, d);
    } else if (c == fw::Command::Heartbeat &&
               d.integer(H::state) == static_cast<std::int64_t>(firmware::DriveState::Fault)) {
      const auto code = static_cast<firmware::FaultCode>(d.integer(H::fault));
      throw ExperimentFailed(
          fmt::format("the drive faulted after {} of the experiment's {} samples with {}",
                      samples.size(), count, fault_text(code)));
    }
  }
  return samples;
}

}  // namespace

Experiment drive_experiment(const IdentifyOptions& o,
                            const parameters::ExperimentFile& experiment) {
  DriveSession session(o.bus, o.node, o.candump);
  Experiment e;
  e.source = fmt::format("the drive on {}", o.bus);
  if (const auto cleared = session.clear_old_fault(o.clear_faults)) {
    e.warnings.push_back(
        fmt::format("the drive was latched in {} ({}) from before: cleared "
                    "(--clear-faults)",
                    name_of(*cleared), static_cast<int>(*cleared)));
  }
  e.drive = drive_set(o, session.bus(), session.requests(), e.warnings);
  if (const auto refused = parameters::experiment_refusal(experiment, e.drive.parameters, 0.0F)) {
    throw std::runtime_error(*refused);
  }
  session.command(fw::DriveCommandAction::Enable, firmware::DriveState::Ready);
  can::start_identification(session.bus(), session.requests(), experiment.set, {});
  const double T_E = static_cast<double>(e.drive.parameters.T_E);
  const auto count =
      static_cast<std::size_t>(std::lround(static_cast<double>(experiment.set.duration) / T_E));
  constexpr std::chrono::milliseconds kQuiet(2000);  // the heartbeat's period is far shorter
  e.record = identification::record_of(collect_samples(session, count, T_E, kQuiet), T_E);
  // The experiment over, the drive is left as a bare drive is: disabled, its bridge inhibited.
  session.command(fw::DriveCommandAction::Disable, firmware::DriveState::Disabled);
  session.close();
  return e;
}

}  // namespace slimo::cli
