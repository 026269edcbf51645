#include "sil/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slimo::sil {

namespace {

constexpr double kSignificantOvershootPct = 1.0;

double output(const SimulationResult& r, const TraceRow& row) {
  return r.speed_control ? row.n : row.theta;
}

// Time at which y crosses `level` between rows a and b (linear interpolation).
double crossing(const TraceRow& a, double ya, const TraceRow& b, double yb, double level) {
  if (yb == ya) {
    return b.t;
  }
  return a.t + (level - ya) / (yb - ya) * (b.t - a.t);
}

// RMS of reference - output over the last 20 % of the run, time-weighted: the trace is held
// piecewise between rows, so a limit cycle around the set point shows as a non-zero value.
double final_error_rms(const SimulationResult& r) {
  const auto& tr = r.trace;
  const double from = 0.8 * tr.back().t;
  double sum = 0.0, span = 0.0;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    const double t0 = std::max(tr[k - 1].t, from);
    if (tr[k].t <= t0) {
      continue;
    }
    const double e = tr[k - 1].reference - output(r, tr[k - 1]);
    sum += e * e * (tr[k].t - t0);
    span += tr[k].t - t0;
  }
  return span > 0.0 ? std::sqrt(sum / span) : 0.0;
}

}  // namespace

Metrics compute_metrics(const SimulationResult& r) {
  Metrics m;
  m.sim_seconds = r.sim_seconds;
  m.wall_seconds = r.wall_seconds;
  const auto& tr = r.trace;
  if (tr.empty()) {
    return m;
  }
  const double step = r.target;
  const double sign = step >= 0.0 ? 1.0 : -1.0;
  const double magnitude = std::abs(step);
  // Overshoot and rise time (5.4.8, 5.5.7) of the step's own response: up to a later
  // load-torque step, whose deviation is torque_step_peak_deviation.
  const double response_end = r.torque_step_time > r.step_time
                                  ? r.torque_step_time
                                  : std::numeric_limits<double>::infinity();
  double peak = -INFINITY;
  for (const auto& row : tr) {
    if (row.t >= r.step_time && row.t < response_end) {
      peak = std::max(peak, sign * output(r, row));
    }
    m.peak_current = std::max(m.peak_current, std::abs(row.i));
    m.peak_speed = std::max(m.peak_speed, std::abs(row.n));
  }
  const bool overshoot = magnitude > 0.0 && peak > magnitude;
  m.overshoot_pct = overshoot ? (peak - magnitude) / magnitude * 100.0 : 0.0;
  // The rise time counts to the first crossing when the response overshoots (5.5.7), to
  // 90 % when it does not (5.4.8); a ripple-sized excess (< 1 % of the step, the switching
  // ripple of the real modes) is not an overshoot for this choice.
  const bool overshoots = m.overshoot_pct > kSignificantOvershootPct;
  const double rise_level = overshoots ? magnitude : 0.9 * magnitude;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    const double y0 = sign * output(r, tr[k - 1]), y1 = sign * output(r, tr[k]);
    if (tr[k].t >= r.step_time && y0 < rise_level && y1 >= rise_level) {
      m.rise_time_s = crossing(tr[k - 1], y0, tr[k], y1, rise_level) - r.step_time;
      break;
    }
  }
  // Settling (+-2 % of the step) and in-position (one count, positions only) times: the
  // last exits from the band around the reference in force, and the final error to it.
  const double band = 0.02 * magnitude;
  // cppcheck-suppress duplicateAssignExpression
  double last_out = r.step_time;  // last time outside the 2 % band
  double last_far = r.step_time;  // last time more than one count away
  for (const auto& row : tr) {
    const double error = std::abs(row.reference - output(r, row));
    if (error > band) {
      last_out = row.t;
    }
    if (!r.speed_control && std::abs(row.reference - row.theta) > r.quantum) {
      last_far = row.t;
    }
  }
  m.settling_time_s = last_out - r.step_time;
  m.in_position_time_s = last_far - r.step_time;
  m.final_error = tr.back().reference - output(r, tr.back());
  m.final_error_rms = final_error_rms(r);
  m.load_stick_slip_transitions = r.load_stick_slip_transitions;
  if (r.torque_step_time >= 0.0) {  // the disturbance response (figs 6.9b, 6.19b, 6.28b)
    for (const auto& row : tr) {
      if (row.t >= r.torque_step_time) {
        m.torque_step_peak_deviation =
            std::max(m.torque_step_peak_deviation, std::abs(row.reference - output(r, row)));
      }
    }
  }
  // t_hg: from the step until s first changes sign (reaches the switching surface).
  for (std::size_t k = 1; k < tr.size(); ++k) {
    if (tr[k].t > r.step_time && tr[k - 1].t >= r.step_time &&
        ((tr[k - 1].s > 0.0) != (tr[k].s > 0.0) || tr[k].sliding)) {
      const double t0 = tr[k - 1].t, t1 = tr[k].t;
      const double s0 = tr[k - 1].s, s1 = tr[k].s;
      m.t_hg_s = (tr[k].sliding && !tr[k - 1].sliding ? t1 : t0 + s0 / (s0 - s1) * (t1 - t0)) -
                 r.step_time;
      break;
    }
  }
  // Largest switching frequency over 1 ms windows: a period has two transitions.
  const auto& sw = r.switching_times;
  std::size_t first = 0;
  for (std::size_t k = 0; k < sw.size(); ++k) {
    while (sw[k] - sw[first] > 1e-3) {
      ++first;
    }
    m.max_switching_hz = std::max(m.max_switching_hz, static_cast<double>(k - first) / 2.0 / 1e-3);
  }
  // Current-limit reversals: w_1 saturated at one limit, later at the opposite one.
  int last = 0;
  const double limit = r.current_limit * (1.0 - 1e-6);
  for (const auto& row : tr) {
    const int at = row.w1 >= limit ? 1 : row.w1 <= -limit ? -1 : 0;
    if (at != 0 && at != last) {
      m.current_limit_reversals += last != 0 ? 1 : 0;
      last = at;
    }
  }
  return m;
}

nlohmann::json metrics_json(const Metrics& m) {
  return {{"rise_time_s", m.rise_time_s},
          {"overshoot_pct", m.overshoot_pct},
          {"settling_time_s", m.settling_time_s},
          {"in_position_time_s", m.in_position_time_s},
          {"t_hg_s", m.t_hg_s},
          {"max_switching_hz", m.max_switching_hz},
          {"current_limit_reversals", m.current_limit_reversals},
          {"peak_current", m.peak_current},
          {"peak_speed", m.peak_speed},
          {"final_error", m.final_error},
          {"final_error_rms", m.final_error_rms},
          {"load_stick_slip_transitions", m.load_stick_slip_transitions},
          {"torque_step_peak_deviation", m.torque_step_peak_deviation},
          {"sim_seconds", m.sim_seconds},
          {"wall_seconds", m.wall_seconds}};
}

}  // namespace slimo::sil
