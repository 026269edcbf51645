// The figures of a step response (thesis 5.4.8, 5.5.7), computed row by row as a run makes
// its trace, so that no trace needs to be kept. Every figure refers to the commanded set
// points (the scenario's theta_c or n_c steps), never to the controller's own reference,
// which freezes when the drive faults.
//
// When a figure is reached (else it is empty: JSON null, "not reached" in text):
//   rise time     the output crossed 90 % of the first step (the step itself when the
//                 response overshoots by more than 1 %), measured from the step's time;
//   overshoot     the output crossed the first set point; the peak before a later torque step;
//   settling      at the end, the error to the set point in force has stayed within 2 % of
//                 the step (one count for a zero position step) for at least kHoldTime; the
//                 time is its last entry into that band;
//   in position   positions only: at the end, the measured error |theta_c - theta_measured|
//                 (the encoder reading, floored to counts as the drive reads it) has stayed
//                 within the band (TraceRecording::in_position_band counts) for kHoldTime or
//                 more; the time is its last entry. On the measured error, which at rest
//                 stays on whole counts, a longer run does not move it (the true error
//                 wanders around one count and made "one count for good" a matter of the
//                 last tiny excursion);
//   t_hg          s changed sign (or sliding began) after the step;
//   final_error_rms  the run reached the last 20 % of its planned duration;
//   current_ripple   likewise, with a bridge that switches (not the ideal loop, not the
//                    continuous regulator);
//   torque_step_peak_deviation  the run reached the first torque step after t = 0.
// The final error, peaks, switching and reversals are always what happened.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "sil/floor_exact.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::sil {

// How long an error must stay inside its band to count as settled or in position.
inline constexpr double kHoldTime = 0.02;  // s
// The window of the largest switching frequency (max_switching_hz).
inline constexpr double kSwitchingWindow = 1e-3;  // s

struct MetricsSetup {
  std::vector<TimedValue> setpoints;  // the commanded steps; 0 before the first
  double torque_step_time = -1.0;     // first load-torque step after t = 0; < 0: none
  double counts_per_unit = 1.0;       // N_cap: the encoder's counts per unit of position
  double in_position_band = 1.0;      // counts
  double current_limit = 0.0;         // k_i i_max
  double k_i = 0.0;       // the switching loop's gain (s = w_1 - k_i i); 0: none (current_ripple)
  double duration = 0.0;  // the planned duration (the RMS window)
  bool speed_control = false;
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(MetricsSetup setup);
  void add(const TraceRow& row);
  void add_switching(double t);
  // The figures of the rows so far, the run having ended at end_time.
  [[nodiscard]] Metrics finish(double end_time) const;

 private:
  [[nodiscard]] double output(const TraceRow& row) const;
  [[nodiscard]] double commanded(double t) const;
  // The set point in force at t, for rows in time order: the schedule is walked once.
  double commanded_at(double t);
  void track_response(const TraceRow& row, double y);
  void track_bands(const TraceRow& row, double y, double commanded, double error);
  void track_surface(const TraceRow& row);
  void track_current_limit(const TraceRow& row);
  void grow_switching_ring();
  // Time at which y crosses `level` between (t0, y0) and (t1, y1) (linear interpolation).
  static double crossing(double t0, double y0, double t1, double y1, double level) {
    if (y1 == y0) {
      return t1;
    }
    return t0 + (level - y0) / (y1 - y0) * (t1 - t0);
  }

  MetricsSetup s_;
  double step_time_ = 0.0, magnitude_ = 0.0, sign_ = 1.0, response_end_ = 0.0;
  double settling_band_ = 0.0;
  bool started_ = false;  // a first row was added
  struct Previous {       // what the next row is compared with
    double t = 0.0, y = 0.0, s = 0.0;
    bool sliding = false;
  } previous_;
  double previous_error_ = 0.0;
  std::size_t next_setpoint_ = 0;  // of s_.setpoints: the first not yet in force
  double next_setpoint_time_ = std::numeric_limits<double>::infinity();  // its time
  double setpoint_ = 0.0;
  double peak_ = 0.0;  // sign * output, in the step's response window
  bool peak_seen_ = false;
  std::optional<double> crossing_90_, crossing_100_;  // absolute times
  std::optional<double> in_band_since_;               // the 2 % band, since its last entry
  std::optional<double> in_position_since_;           // the in-position band, likewise
  std::optional<double> t_hg_;
  double rms_sum_ = 0.0, rms_span_ = 0.0;
  // s over the RMS window, with a bridge that switches: its extremes are at rows
  double s_low_ = std::numeric_limits<double>::infinity();
  double s_high_ = -std::numeric_limits<double>::infinity();
  std::optional<double> torque_deviation_;
  // The transitions of the last 1 ms, oldest first, in a ring whose size is a power of two:
  // once it has grown to the busiest window a transition costs a store and a compare.
  std::vector<double> switching_ring_ = std::vector<double>(64);
  std::size_t switching_first_ = 0, switching_count_ = 0;
  std::size_t max_switching_in_window_ = 0;
  double limit_ = 0.0;     // w_1 at a current limit: k_i i_max, less a relative 1e-6
  double rms_from_ = 0.0;  // the RMS window's start: the last 20 % of the planned duration
  int last_limit_ = 0, limit_reversals_ = 0;
  double peak_current_ = 0.0, peak_speed_ = 0.0;
};

// What a run does with each row it makes: the metrics, the streamed trace, the kept trace.
class RunRecorder {
 public:
  RunRecorder(const TraceRecording& recording, MetricsSetup setup)
      : recording_(recording), metrics_(std::move(setup)) {}
  // An event's row: to the metrics, and out of the run unless a rate leaves events out. A
  // change of the bridge voltage u from the last row is a transition (a switching) when the
  // loop has a bridge that switches (not the ideal loop, whose u is continuous).
  void row(const TraceRow& r, bool switching_bridge, SimulationResult& result);
  // row() of the row make() returns. When no row leaves the run the row goes to the metrics
  // alone, so that a row made inline stays in registers, and what the metrics do not read
  // is never stored.
  template <typename Make>
  void record(const Make& make, bool switching_bridge, SimulationResult& result) {
    if (wants_signals()) {
      row(make(), switching_bridge, result);
    } else {
      measure(make(), switching_bridge, result);
    }
  }
  // A row at an instant of the trace's rate: out of the run only.
  void instant(const TraceRow& r, SimulationResult& result);
  // Whether rows leave the run: else only the metrics read them.
  [[nodiscard]] bool wants_signals() const { return recording_.rows_leave_run(); }
  [[nodiscard]] Metrics finish(double end_time) const { return metrics_.finish(end_time); }

 private:
  void emit(const TraceRow& r, SimulationResult& result) const;
  void switching(double t, SimulationResult& result);
  [[gnu::always_inline]] void measure(const TraceRow& r, bool switching_bridge,
                                      SimulationResult& result);  // the metrics
  const TraceRecording& recording_;
  MetricsAccumulator metrics_;
  double last_u_ = 0.0;  // the bridge voltage of the last event's row
};

// The per-row work, inline: a run calls it at every event.

inline double MetricsAccumulator::output(const TraceRow& row) const {
  return s_.speed_control ? row.n : row.theta;
}

inline double MetricsAccumulator::commanded_at(double t) {
  while (t >= next_setpoint_time_) {
    setpoint_ = s_.setpoints[next_setpoint_++].value;
    next_setpoint_time_ = next_setpoint_ < s_.setpoints.size()
                              ? s_.setpoints[next_setpoint_].t
                              : std::numeric_limits<double>::infinity();
  }
  return setpoint_;
}

inline void MetricsAccumulator::add(const TraceRow& row) {
  const double y = output(row);
  const double commanded = commanded_at(row.t);
  const double error = commanded - y;
  peak_current_ = std::max(peak_current_, std::abs(row.i));
  peak_speed_ = std::max(peak_speed_, std::abs(row.n));
  if (started_) {
    track_response(row, y);
    track_surface(row);
    // The RMS is time-weighted: the trace is held piecewise between rows, so a limit cycle
    // around the set point shows as a non-zero value.
    const double from = std::max(previous_.t, rms_from_);
    if (row.t > from) {
      rms_sum_ += previous_error_ * previous_error_ * (row.t - from);
      rms_span_ += row.t - from;
    }
    if (row.t >= rms_from_) {
      s_low_ = std::min(s_low_, row.s);
      s_high_ = std::max(s_high_, row.s);
    }
  }
  track_bands(row, y, commanded, std::abs(error));
  if (s_.torque_step_time >= 0.0 && row.t >= s_.torque_step_time) {
    torque_deviation_ = std::max(torque_deviation_.value_or(0.0), std::abs(error));
  }
  track_current_limit(row);
  previous_ = {row.t, y, row.s, row.sliding};
  previous_error_ = error;
  started_ = true;
}

inline void MetricsAccumulator::track_response(const TraceRow& row, double y) {
  if (row.t < step_time_) {
    return;
  }
  if (row.t < response_end_) {
    peak_ = peak_seen_ ? std::max(peak_, sign_ * y) : sign_ * y;
    peak_seen_ = true;
  }
  const double y0 = sign_ * previous_.y, y1 = sign_ * y;
  for (auto [level, time] :
       {std::pair{0.9 * magnitude_, &crossing_90_}, std::pair{magnitude_, &crossing_100_}}) {
    if (!*time && magnitude_ > 0.0 && y0 < level && y1 >= level) {
      *time = crossing(previous_.t, y0, row.t, y1, level);
    }
  }
}

// The 2 % band (settling) and the in-position band on the measured error: their last entries.
inline void MetricsAccumulator::track_bands(const TraceRow& row, double y, double commanded,
                                            double error) {
  if (error > settling_band_) {
    in_band_since_.reset();
  } else if (!in_band_since_) {
    in_band_since_ = row.t;
  }
  if (s_.speed_control || row.t < step_time_) {
    return;
  }
  const double measured = floor_exact(y * s_.counts_per_unit);  // the encoder reading, counts
  const double measured_error = std::abs(commanded * s_.counts_per_unit - measured);
  if (measured_error > s_.in_position_band) {
    in_position_since_.reset();
  } else if (!in_position_since_) {
    in_position_since_ = row.t;
  }
}

// t_hg: from the step until s first changes sign (reaches the switching surface).
inline void MetricsAccumulator::track_surface(const TraceRow& row) {
  if (t_hg_ || row.t <= step_time_ || previous_.t < step_time_) {
    return;
  }
  if ((previous_.s > 0.0) != (row.s > 0.0) || row.sliding) {
    const double s0 = previous_.s, s1 = row.s;
    const double t = row.sliding && !previous_.sliding
                         ? row.t
                         : previous_.t + s0 / (s0 - s1) * (row.t - previous_.t);
    t_hg_ = t - step_time_;
  }
}

// Current-limit reversals: w_1 saturated at one limit, later at the opposite one.
inline void MetricsAccumulator::track_current_limit(const TraceRow& row) {
  const int at = row.w1 >= limit_ ? 1 : row.w1 <= -limit_ ? -1 : 0;
  if (at != 0 && at != last_limit_) {
    limit_reversals_ += last_limit_ != 0 ? 1 : 0;
    last_limit_ = at;
  }
}

// The largest switching frequency over 1 ms windows: a period has two transitions.
inline void MetricsAccumulator::add_switching(double t) {
  if (switching_count_ == switching_ring_.size()) {
    grow_switching_ring();
  }
  const std::size_t mask = switching_ring_.size() - 1;
  switching_ring_[(switching_first_ + switching_count_) & mask] = t;
  ++switching_count_;
  while (t - switching_ring_[switching_first_] > kSwitchingWindow) {
    switching_first_ = (switching_first_ + 1) & mask;
    --switching_count_;
  }
  max_switching_in_window_ = std::max(max_switching_in_window_, switching_count_ - 1);
}

inline void RunRecorder::measure(const TraceRow& r, bool switching_bridge,
                                 SimulationResult& result) {
  if (switching_bridge && r.u != last_u_) {
    switching(r.t, result);
  }
  last_u_ = r.u;
  metrics_.add(r);
}

inline void RunRecorder::row(const TraceRow& r, bool switching_bridge, SimulationResult& result) {
  measure(r, switching_bridge, result);
  if (wants_signals() && (recording_.rate == 0.0 || recording_.events)) {
    emit(r, result);
  }
}

inline void RunRecorder::switching(double t, SimulationResult& result) {
  metrics_.add_switching(t);
  if (recording_.keep_trace) {
    result.switching_times.push_back(t);
  }
}

[[nodiscard]] nlohmann::json metrics_json(const Metrics& m);

}  // namespace slimo::sil
