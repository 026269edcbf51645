#include "sil/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slimo::sil {

namespace {

constexpr double kSignificantOvershootPct = 1.0;
nlohmann::json or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

MetricsAccumulator::MetricsAccumulator(MetricsSetup setup) : s_(std::move(setup)) {
  if (!s_.setpoints.empty()) {
    next_setpoint_time_ = s_.setpoints.front().t;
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

double MetricsAccumulator::commanded(double t) const {
  double v = 0.0;
  for (const auto& sp : s_.setpoints) {
    v = sp.t <= t ? sp.value : v;
  }
  return v;
}

// The ring full: twice its size, its transitions oldest first.
void MetricsAccumulator::grow_switching_ring() {
  std::rotate(switching_ring_.begin(),
              switching_ring_.begin() + static_cast<std::ptrdiff_t>(switching_first_),
              switching_ring_.end());
  switching_first_ = 0;
  switching_ring_.resize(2 * switching_ring_.size());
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
    if (s_.k_i > 0.0 && s_high_ >= s_low_) {
      m.current_ripple = (s_high_ - s_low_) / s_.k_i;  // s = k_i (w_1 / k_i - i)
    }
  }
  m.torque_step_peak_deviation = torque_deviation_;
  return m;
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
          {"current_ripple", or_null(m.current_ripple)},
          {"load_stick_slip_transitions", m.load_stick_slip_transitions},
          {"torque_step_peak_deviation", or_null(m.torque_step_peak_deviation)},
          {"sim_seconds", m.sim_seconds},
          {"wall_seconds", m.wall_seconds}};
}

}  // namespace slimo::sil
