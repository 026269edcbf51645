// What a SIL run takes and gives: the setup, the recorded trace and the metrics.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/enum_names.hpp"
#include "firmware/parameter_set.hpp"
#include "plant_models/dry_friction.hpp"
#include "plant_models/plant_parameters.hpp"
#include "sil/hysteresis_current_loop.hpp"

namespace slimo::sil {

// The simulation modes of SliMoDeSi (7.2.8).
enum class SimulationMode { HybridReal, HybridIdeal, HybridPwm, ContinuousReal, ContinuousIdeal };
[[nodiscard]] bool is_hybrid(SimulationMode m);
[[nodiscard]] CurrentLoopKind loop_kind(SimulationMode m);

struct TimedValue {
  double t = 0.0;
  double value = 0.0;
};

struct DacSettings {
  int bits = 12;             // signed: codes -(2^(bits-1)-1) .. 2^(bits-1)-1
  double full_scale = 1.25;  // w_1 at the largest code
};

// One recorded instant.
struct TraceRow {
  double t = 0.0;
  double i = 0.0;
  double n = 0.0, theta = 0.0;      // the controlled side: the motor (rigid) or the load (two-mass)
  double m_t = 0.0;                 // two-mass: transmitted torque (6.48f)
  double n_M = 0.0, theta_M = 0.0;  // motor side (rigid: n, theta)
  bool load_stuck = false;          // the load (rigid: the motor) held by stiction
  double s = 0.0, u = 0.0, u_eq = 0.0;
  double w1 = 0.0;  // the current reference the analog loop receives
  double reference = 0.0;
  double e_n = 0.0, w_n = 0.0, e_1 = 0.0, x_R = 0.0;  // limiter chain and integrator
  bool speed_limited = false, current_limited = false, sliding = false;
};

struct SimulationResult {
  std::vector<TraceRow> trace;
  std::vector<double> switching_times;  // bridge transitions
  double step_time = 0.0;               // time of the set-point step
  double target = 0.0;
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
  double quantum = 0.0;        // one encoder count (per-unit position)
  double current_limit = 0.0;  // k_i i_max
  bool speed_control = false;
  bool two_mass = false;
  int load_stick_slip_transitions = 0;  // changes of the load between stuck and moving
  double torque_step_time = -1.0;       // first load-torque step after t = 0; < 0: none
};

// A run that must stop before its end (another node on the bus, an exploding event rate, a
// lost peer, a signal): thrown from inside a run, which then ends as outcome "aborted" at
// virtual time t with this reason (what()), its metrics those of the part that ran.
class RunAborted : public std::runtime_error {
 public:
  RunAborted(double t, const std::string& reason) : std::runtime_error(reason), t_(t) {}
  [[nodiscard]] double t() const { return t_; }

 private:
  double t_ = 0.0;
};

// Progress of a long run on stderr, every two seconds of wall time.
class ProgressReport {
 public:
  explicit ProgressReport(std::string command) : command_(std::move(command)) {}
  void update(double t, double duration);

 private:
  std::string command_;  // names the lines: "slimo sil: 40 % ..."
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double next_ = 2.0;  // s of wall time
};

// The first change of the resistant torque after t = 0 (a disturbance), or -1.
[[nodiscard]] double first_torque_step(const std::vector<TimedValue>& resistant_torque);

}  // namespace slimo::sil

namespace slimo {

template <>
struct EnumNames<sil::SimulationMode> {
  static constexpr std::array entries{
      EnumName{sil::SimulationMode::HybridReal, "hybrid-real"},
      EnumName{sil::SimulationMode::HybridIdeal, "hybrid-ideal"},
      EnumName{sil::SimulationMode::HybridPwm, "hybrid-pwm"},
      EnumName{sil::SimulationMode::ContinuousReal, "continuous-real"},
      EnumName{sil::SimulationMode::ContinuousIdeal, "continuous-ideal"},
  };
};

}  // namespace slimo
