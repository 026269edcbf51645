// SIL scenarios: TOML files in scenarios/ that say everything a run needs.
//
//   [plant]      preset = "rigid" (or a plant file), set = { T_m = 0.3, ... }
//   [friction]   viscous, coulomb, stiction (per-unit torques) on the load (rigid: the motor)
//   [motor_friction] the same on the motor side of the two-mass axis
//   [design]     structure, te, poles, kw, method, speed_model, design_model,
//                gains = { K_n = 39.91, ... } (explicit values override the design)
//   [limits]     i_max, n_max, speed_limit ("none", "fixed", "segments:N",
//   "braking-curve[:SHARE]"),
//                m_r_max
//                (a limit: a per-unit number, or a string with a unit, "2.5A", "3000rpm", "1.5Nm")
//   [run]        mode, duration, speed ("difference", "observer", "ideal"), delay,
//                dac_bits, dac_full_scale, in_position_band (counts), current_loop
//                ("analog", "digital:FS", "digital-pwm:FS"), adc_bits, adc_full_scale, adc_delay
//   [[setpoint]] t, value        (theta_c, or n_c for the speed structure)
//   [[torque]]   t, value        (resistant torque steps)
//   [output]     trace, plot, trace_rate, trace_events, json, units ("pu" or "si")
// Every key is optional except at least one [[setpoint]]; unknown keys and bad values are
// errors naming the file, the line and the key. `slimo sil --scenario` overlays its flags.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "plant_models/per_unit_bases.hpp"

namespace slimo::parameters {

// A set point or a resistant torque from time t. A torque may be in N m (si: "0.5Nm"),
// converted on the simulated plant's bases; a set point is per-unit.
struct ScenarioStep {
  double t = 0.0;
  double value = 0.0;
  bool si = false;
};

// Dry friction, each value optional (a scenario's stiction defaults to its coulomb, a flag's
// coulomb to its stiction: each source resolves its own default). The torques are per-unit
// or in N m; the viscous coefficient per-unit.
struct FrictionFields {
  std::optional<double> viscous;
  std::optional<plant_models::PhysicalValue> coulomb, stiction;
};

// Where a value came from, for the message that refuses it: "FILE:LINE: KEY" for each value
// a scenario file gave (KEY as the file spells it; a step is "setpoint.N" or "torque.N", N
// from 0), no entry for a flag's or a default's value. overlay() drops the entry of a value
// that the layer above replaces.
using Origins = std::map<std::string, std::string, std::less<>>;

// The origin of `key`, or nothing (a flag's or a default's value).
[[nodiscard]] std::optional<std::string> origin_of(const Origins& origins, std::string_view key);

// How a message names a value: "FILE:LINE: key = VALUE" when a file gave it, else
// "FLAG VALUE" (FLAG as the command line spells it).
[[nodiscard]] std::string source_of(const Origins& origins, std::string_view key,
                                    std::string_view flag, std::string_view value);

// A record of optional fields: what a scenario file says, what the command line's flags say
// (the same record), and the commands' defaults; overlay() stacks them. Text fields stay text
// (structure, method, poles, ...): the command line turns them into typed requests.
//
// What designs the controller: [plant], [design] but its gains, [limits].
struct DesignFields {
  std::optional<std::string> plant;
  std::vector<std::pair<std::string, double>> plant_set;  // in order: a later value wins
  std::optional<std::string> structure, poles, kw, method, speed_model, design_model;
  std::optional<double> te;
  // Per-unit, or with a unit (a current, a speed, a torque: "2.5A", "3000rpm", "1.5Nm").
  std::optional<plant_models::PhysicalValue> i_max, n_max, m_r_max;
  std::optional<std::string> speed_limit;
  Origins origins;
};

// The widest in-position band, in counts of the encoder reading: a wider one says nothing of
// the position.
inline constexpr double kMaxInPositionBand = 1e6;
// The highest fixed trace rate [Hz]: a row every microsecond.
inline constexpr double kMaxTraceRate = 1e6;

// What the SIL runs with it: [friction], [motor_friction], the gains, [run], the steps, [output].
struct RunFields {
  FrictionFields friction;                            // the load (rigid: the motor)
  FrictionFields motor_friction;                      // two-mass: the motor side
  std::vector<std::pair<std::string, double>> gains;  // in order: a later value wins
  std::optional<std::string> mode, speed;
  std::optional<double> duration, delay, dac_full_scale;
  std::optional<int> dac_bits;
  std::optional<std::string> current_loop;  // parameters/current_loop_choice.hpp
  std::optional<int> adc_bits;
  std::optional<double> adc_full_scale, adc_delay;
  std::optional<double> in_position_band;       // counts of the encoder reading
  std::vector<ScenarioStep> setpoints, torque;  // a list given replaces the one below
  std::optional<std::string> trace, plot;
  std::optional<double> trace_rate;  // Hz: trace rows at this rate (the exact state there)
  std::optional<bool> trace_events;  // with trace_rate: every event's row too
  std::optional<bool> json;
  std::optional<std::string> units;  // "pu" or "si": the result's and the trace's units
  Origins origins;
};

struct Scenario {
  DesignFields design;
  RunFields run;
};

// `over` over `under`, field by field: a value given wins, a list of steps given replaces,
// the NAME = VALUE lists (plant_set, gains) append.
[[nodiscard]] DesignFields overlay(DesignFields under, const DesignFields& over);
[[nodiscard]] Scenario overlay(Scenario under, const Scenario& over);

// Throws ParameterFileError ("file:line: ...").
[[nodiscard]] Scenario read_scenario(const std::filesystem::path& path);

}  // namespace slimo::parameters
