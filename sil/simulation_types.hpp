// What a SIL run takes and gives: the setup, the recorded trace and the metrics.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "firmware/enum_names.hpp"
#include "firmware/parameter_set.hpp"
#include "firmware/supervisor.hpp"
#include "plant_models/dry_friction.hpp"
#include "plant_models/plant_parameters.hpp"
#include "sil/controller_link.hpp"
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

// What a run does with its rows besides the metrics, which it computes as it goes: memory
// stays bounded whatever the duration unless keep_trace asks for the rows in memory.
// The rows that leave the run (on_row, keep_trace) are every event's, or with a rate the
// instants k / rate (the exact state there), and the events' too if `events`. The metrics
// always see every event and never the rate's instants: they do not depend on the trace.
struct TraceRecording {
  std::function<void(const TraceRow&)> on_row;  // each row as it is made (a CSV file); or none
  bool keep_trace = false;  // also keep the rows and the switching times in the result (tests)
  double in_position_band = 1.0;  // counts of the encoder reading (Metrics::in_position_time_s)
  double rate = 0.0;              // Hz; 0: a row at every event
  bool events = false;            // with a rate: the event rows too
  // Whether rows leave the run (streamed or kept): else only the metrics read them.
  [[nodiscard]] bool rows_leave_run() const { return on_row != nullptr || keep_trace; }
};

// The instants of a fixed-rate trace, k / rate for k = 0, 1, ...; none without a rate.
class TraceClock {
 public:
  explicit TraceClock(double rate) : rate_(rate) {}
  [[nodiscard]] double next() const {
    return rate_ > 0.0 ? static_cast<double>(k_) / rate_ : std::numeric_limits<double>::infinity();
  }
  // Whether the run at t has reached the next instant; if so, the one after becomes next.
  bool reached(double t) {
    if (t < next()) {
      return false;
    }
    ++k_;
    return true;
  }

 private:
  double rate_ = 0.0;
  std::uint64_t k_ = 0;
};

// A fault the drive latched, at the sampling instant the plant learnt of it.
struct FaultEvent {
  double t = 0.0;
  firmware::FaultCode code = firmware::FaultCode::None;
};

// The figures of a step response, each empty when the run did not reach it (sil/metrics.hpp
// says when each one is reached).
struct Metrics {
  std::optional<double> rise_time_s;         // 0 -> 90 % without overshoot, else to the crossing
  std::optional<double> overshoot_pct;       // once the set point is crossed
  std::optional<double> settling_time_s;     // entry into the 2 % band for good
  std::optional<double> in_position_time_s;  // last entry into the in-position band
  std::optional<double> t_hg_s;              // first interval out of sliding mode after the step
  double max_switching_hz = 0.0;             // over 1 ms windows
  int current_limit_reversals = 0;
  double peak_current = 0.0;
  double peak_speed = 0.0;
  double final_error = 0.0;               // the commanded set point minus the output at the end
  std::optional<double> final_error_rms;  // over the last 20 % of the planned duration
  // The current's error w_1 / k_i - i, peak to peak over the same window: at rest in a run
  // that settles, the band the loop holds (2 Delta_sh / k_i for the comparator, 5.6).
  std::optional<double> current_ripple;
  int load_stick_slip_transitions = 0;  // the load (rigid: the motor) sticking or slipping
  std::optional<double> torque_step_peak_deviation;  // largest error after a torque step
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
};

// How a run ended (README "The verdict of a run").
enum class Outcome { Settled, NotSettled, Faulted, Aborted };

struct SimulationResult {
  Metrics metrics;
  std::vector<FaultEvent> faults;                   // every fault latched, in order
  std::optional<firmware::DriveState> final_state;  // none: the continuous regulator
  std::optional<double> abort_time;                 // set when a RunAborted stopped the run
  std::string abort_reason;
  std::vector<TraceRow> trace;          // only with TraceRecording::keep_trace
  std::vector<double> switching_times;  // bridge transitions, likewise
  // What an identifying drive streamed, at each sampling instant t it streamed.
  std::vector<std::pair<double, IdentificationReading>> identification;
  double step_time = 0.0;  // of the first set point (the plot's zoom)
  bool two_mass = false;
  // What the plot draws besides the rows: the set points' quantity (a speed for the speed
  // structure), the bridge's ±u_max (its frame) and the load-torque steps (its marks).
  bool speed_control = false;
  double u_max = 1.0;  // the bridge's largest |u|
  std::vector<TimedValue> resistant_torque;
};

// A result before its run: what the run was asked (the plot's step time, plant kind, set-point
// quantity, bridge and torque steps), the rest left to the run.
[[nodiscard]] SimulationResult result_for(const plant_models::PlantParameters& plant,
                                          const CurrentLoopSettings& loop,
                                          const std::vector<TimedValue>& setpoints,
                                          const std::vector<TimedValue>& resistant_torque,
                                          bool speed_control);

// aborted, else faulted, else settled when the settling time was reached, else not_settled.
[[nodiscard]] Outcome outcome_of(const SimulationResult& r);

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

// Runs `loop`, a run's propagation: a RunAborted thrown inside it ends the run with its time
// and reason kept in `result`, so that the metrics of the part that ran still follow.
template <typename Loop>
void run_until_aborted(SimulationResult& result, Loop&& loop) {
  try {
    std::forward<Loop>(loop)();
  } catch (const RunAborted& e) {
    result.abort_time = e.t();
    result.abort_reason = e.what();
  }
}

// Wall time since `start`, in seconds (a run's wall_seconds).
[[nodiscard]] inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Progress of a long run on stderr, every two seconds of wall time.
class ProgressReport {
 public:
  explicit ProgressReport(std::string command) : command_(std::move(command)) {}
  // Called at every time event: the clock is read at one call in kCallsPerClockRead (a read
  // costs some 25 ns here, as much as a PWM edge's whole bookkeeping; 1024 calls are well
  // under a millisecond of any run).
  void update(double t, double duration) {
    if (++calls_ % kCallsPerClockRead == 0) {
      report(t, duration);
    }
  }

 private:
  static constexpr unsigned kCallsPerClockRead = 1024;
  void report(double t, double duration);
  std::string command_;  // names the lines: "slimo sil: 40 % ..."
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double next_ = 2.0;  // s of wall time
  unsigned calls_ = 0;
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

template <>
struct EnumNames<sil::Outcome> {
  static constexpr std::array entries{
      EnumName{sil::Outcome::Settled, "settled"},
      EnumName{sil::Outcome::NotSettled, "not_settled"},
      EnumName{sil::Outcome::Faulted, "faulted"},
      EnumName{sil::Outcome::Aborted, "aborted"},
  };
};

}  // namespace slimo
