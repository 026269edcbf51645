#include "sil/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slimo::sil {

namespace {

constexpr double kSignificantOvershootPct = 1.0;
constexpr double kSwitchingWindow = 1e-3;  // s

// Time at which y crosses `level` between (t0, y0) and (t1, y1) (linear interpolation).
double crossing(double t0, double y0, double t1, double y1, double level) {
  if (y1 == y0) {
    return t1;
  }
  return t0 + (level - y0) / (y1 - y0) * (t1 - t0);
}

nlohmann::json or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

MetricsAccumulator::MetricsAccumulator(MetricsSetup setup) : s_(std::move(setup)) {
  if (!s_.setpoints.empty()) {
    step_time_ = s_.setpoints.front().t;
    const double step = s_.setpoints.front().value;  // from rest at 0
    magnitude_ = std::abs(step);
    sign_ = step >= 0.0 ? 1.0 : -1.0;
  }
  // Overshoot and rise time (5.4.8, 5.5.7) of the step's own response: up to a later
  // load-torque step, whose deviation is torque_step_peak_deviation.
  response_end_ = s_.torque_step_time > step_time_ ? s_.torque_step_time
                                                   : std::numeric_limits<double>::infinity();
  const double one_count = s_.speed_control ? 0.0 : 1.0 / s_.counts_per_unit;
  settling_band_ = magnitude_ > 0.0 ? 0.02 * magnitude_ : one_count;
  limit_ = s_.current_limit * (1.0 - 1e-6);
  rms_from_ = 0.8 * s_.duration;
}

double MetricsAccumulator::output(const TraceRow& row) const {
  return s_.speed_control ? row.n : row.theta;
}

double MetricsAccumulator::commanded(double t) const {
  double v = 0.0;
  for (const auto& sp : s_.setpoints) {
    v = sp.t <= t ? sp.value : v;
  }
  return v;
}

double MetricsAccumulator::commanded_at(double t) {
  while (next_setpoint_ < s_.setpoints.size() && s_.setpoints[next_setpoint_].t <= t) {
    setpoint_ = s_.setpoints[next_setpoint_++].value;
  }
  return setpoint_;
}

void MetricsAccumulator::add(const TraceRow& row) {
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

void MetricsAccumulator::track_response(const TraceRow& row, double y) {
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
void MetricsAccumulator::track_bands(const TraceRow& row, double y, double commanded,
                                     double error) {
  if (error > settling_band_) {
    in_band_since_.reset();
  } else if (!in_band_since_) {
    in_band_since_ = row.t;
  }
  if (s_.speed_control || row.t < step_time_) {
    return;
  }
  const double measured = std::floor(y * s_.counts_per_unit);  // the encoder reading, counts
  const double measured_error = std::abs(commanded * s_.counts_per_unit - measured);
  if (measured_error > s_.in_position_band) {
    in_position_since_.reset();
  } else if (!in_position_since_) {
    in_position_since_ = row.t;
  }
}

// t_hg: from the step until s first changes sign (reaches the switching surface).
void MetricsAccumulator::track_surface(const TraceRow& row) {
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
void MetricsAccumulator::track_current_limit(const TraceRow& row) {
  const int at = row.w1 >= limit_ ? 1 : row.w1 <= -limit_ ? -1 : 0;
  if (at != 0 && at != last_limit_) {
    limit_reversals_ += last_limit_ != 0 ? 1 : 0;
    last_limit_ = at;
  }
}

// The largest switching frequency over 1 ms windows: a period has two transitions.
void MetricsAccumulator::add_switching(double t) {
  if (switching_count_ == switching_ring_.size()) {  // full: twice the size, oldest first
    std::rotate(switching_ring_.begin(),
                switching_ring_.begin() + static_cast<std::ptrdiff_t>(switching_first_),
                switching_ring_.end());
    switching_first_ = 0;
    switching_ring_.resize(2 * switching_ring_.size());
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

Metrics MetricsAccumulator::finish(double end_time) const {
  Metrics m;
  m.sim_seconds = end_time;
  m.peak_current = peak_current_;
  m.peak_speed = peak_speed_;
  m.current_limit_reversals = limit_reversals_;
  m.max_switching_hz = static_cast<double>(max_switching_in_window_) / 2.0 / kSwitchingWindow;
  m.final_error = started_ ? previous_error_ : commanded(end_time);
  if (crossing_100_ && peak_seen_) {
    m.overshoot_pct = (peak_ - magnitude_) / magnitude_ * 100.0;
  }
  // The rise time counts to the first crossing when the response overshoots (5.5.7), to
  // 90 % when it does not (5.4.8); a ripple-sized excess (< 1 % of the step, the switching
  // ripple of the real modes) is not an overshoot for this choice.
  const bool overshoots = m.overshoot_pct.value_or(0.0) > kSignificantOvershootPct;
  if (const auto& rise = overshoots ? crossing_100_ : crossing_90_) {
    m.rise_time_s = *rise - step_time_;
  }
  if (m.overshoot_pct) {
    m.overshoot_pct = std::max(*m.overshoot_pct, 0.0);
  }
  if (in_band_since_ && end_time - *in_band_since_ >= kHoldTime) {
    m.settling_time_s = std::max(*in_band_since_ - step_time_, 0.0);
  }
  if (in_position_since_ && end_time - *in_position_since_ >= kHoldTime) {
    m.in_position_time_s = *in_position_since_ - step_time_;
  }
  m.t_hg_s = t_hg_;
  if (rms_span_ > 0.0 && end_time >= s_.duration) {
    m.final_error_rms = std::sqrt(rms_sum_ / rms_span_);
  }
  m.torque_step_peak_deviation = torque_deviation_;
  return m;
}

void RunRecorder::row(const TraceRow& r, bool switching_bridge, SimulationResult& result) {
  if (switching_bridge && r.u != last_u_) {
    switching(r.t, result);
  }
  last_u_ = r.u;
  metrics_.add(r);
  if (wants_signals() && (recording_.rate == 0.0 || recording_.events)) {
    emit(r, result);
  }
}

void RunRecorder::instant(const TraceRow& r, SimulationResult& result) {
  emit(r, result);
}

void RunRecorder::emit(const TraceRow& r, SimulationResult& result) const {
  if (recording_.on_row) {
    recording_.on_row(r);
  }
  if (recording_.keep_trace) {
    result.trace.push_back(r);
  }
}

void RunRecorder::switching(double t, SimulationResult& result) {
  metrics_.add_switching(t);
  if (recording_.keep_trace) {
    result.switching_times.push_back(t);
  }
}

nlohmann::json metrics_json(const Metrics& m) {
  return {{"rise_time_s", or_null(m.rise_time_s)},
          {"overshoot_pct", or_null(m.overshoot_pct)},
          {"settling_time_s", or_null(m.settling_time_s)},
          {"in_position_time_s", or_null(m.in_position_time_s)},
          {"t_hg_s", or_null(m.t_hg_s)},
          {"max_switching_hz", m.max_switching_hz},
          {"current_limit_reversals", m.current_limit_reversals},
          {"peak_current", m.peak_current},
          {"peak_speed", m.peak_speed},
          {"final_error", m.final_error},
          {"final_error_rms", or_null(m.final_error_rms)},
          {"load_stick_slip_transitions", m.load_stick_slip_transitions},
          {"torque_step_peak_deviation", or_null(m.torque_step_peak_deviation)},
          {"sim_seconds", m.sim_seconds},
          {"wall_seconds", m.wall_seconds}};
}

}  // namespace slimo::sil
