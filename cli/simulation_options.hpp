// The flags of a SIL run, shared by `slimo sil`, `plant` and `pil` (each adds how it reaches
// the controller): the scenario file, the design flags and the run flags. The flags fill the
// same record as the scenario file (parameters/scenario_file.hpp); scenario() stacks the
// defaults, the file and the flags.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/design_options.hpp"
#include "parameters/scenario_file.hpp"
#include "sil/output_units.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::cli {

// Where a caller in this process (the Python module) takes a run's trace rows, besides the
// files: given whether the run is two-mass and its units, the function each row goes to.
using TraceSink = std::function<std::function<void(const sil::TraceRow&)>(
    bool two_mass, const sil::OutputUnits& units)>;

struct SimulationOptions {
  std::string scenario;  // a scenario file; empty: none
  DesignOptions design;
  parameters::RunFields given;            // the run flags CLI11 fills as they are
  std::string gains;                      // --gains K=V,...
  std::vector<std::string> torque_steps;  // --torque-step T0:M_R
  std::string friction;                   // --friction STATIC[,COULOMB]
  bool json = false;
  bool trace_events = false;           // --trace-events
  bool require_settled = false;        // --require-settled: not_settled exits 4
  std::string params;                  // run this parameter set instead of designing
  plant_models::PhysicalValue torque;  // --torque: per-unit, or N m
  std::string candump;                 // record the bus traffic (candump log)
  int node = 1;                        // the controller's node id
  TraceSink trace_sink;                // none from the command line

  // The flags; `run_outputs`: with the run's own files (--trace, --plot, --trace-rate,
  // --trace-events), which a command of many runs (a campaign) has not.
  void add_to(CLI::App& command, bool run_outputs = true);
  // --trace, --plot, --trace-rate, --trace-events.
  void add_outputs_to(CLI::App& command);
  // --candump and --node, after the command's own way to the controller in the help.
  void add_link_to(CLI::App& command);
  // The flags as the record; throws std::runtime_error naming a malformed flag.
  [[nodiscard]] parameters::Scenario flags() const;
  // flags() over the scenario file over run_defaults(); throws as read_scenario does.
  [[nodiscard]] parameters::Scenario fields() const;
};

// What a run flag means when neither it nor a scenario says (design_defaults() included).
[[nodiscard]] parameters::Scenario run_defaults();

// Refuses a run whose numbers exceed the bounds of sil/run_bounds.hpp (a duration, a set
// point or a load step, their count, the constant --torque), naming the flag or the file's
// line and key; throws std::runtime_error.
void check_run_bounds(const parameters::RunFields& f, const plant_models::PhysicalValue& torque);
// |m_r| within the drive's range (sil::kMaxTorque), or an error naming `where`.
void check_torque(double per_unit, const std::string& where);

// The run's duration: the one given, or `fallback` (the default for its step); refuses one
// above kMaxDurationS, or one of more than kMaxControlSteps samplings of T_E.
[[nodiscard]] double run_duration(const parameters::RunFields& f, double fallback, double T_E);

}  // namespace slimo::cli
