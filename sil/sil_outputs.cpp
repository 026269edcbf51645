#include "sil/sil_outputs.hpp"

#include <algorithm>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/output_file.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::sil {

namespace {

// A metric in ms, or "not reached".
std::string milliseconds(const std::optional<double>& s) {
  return s ? fmt::format("{:.4g} ms", *s * 1e3) : "not reached";
}

std::string figure(const std::optional<double>& v, const char* unit) {
  return v ? fmt::format("{:.4g}{}", *v, unit) : "not reached";
}

}  // namespace

// "faulted: command timeout (fault 5) at 0.3 s; drive in FAULT"
std::string outcome_text(const SimulationResult& r) {
  std::string text(name_of(outcome_of(r)));
  if (r.abort_time) {
    text += fmt::format(" at {:.6g} s: {}", *r.abort_time, r.abort_reason);
  }
  for (const auto& f : r.faults) {
    text += fmt::format("{} {} (fault {}) at {:.6g} s", &f == r.faults.data() ? ":" : ",",
                        name_of(f.code), static_cast<int>(f.code), f.t);
  }
  if (r.final_state) {
    text += fmt::format("; drive {} at the end", name_of(*r.final_state));
  }
  return text;
}

std::vector<std::string> trace_columns(bool two_mass, const OutputUnits& u) {
  std::vector<std::string> columns = {u.named("t", "s"),
                                      u.named("i", "A"),
                                      u.named("n", "rad/s"),
                                      u.named("theta", "rad"),
                                      u.named("s", "A"),
                                      u.named("u", "V"),
                                      u.named("u_eq", "V"),
                                      u.named("w1", "A"),
                                      u.named("reference", u.controlled_unit),
                                      u.named("e_n", "A"),
                                      u.named("w_n", "A"),
                                      u.named("e_1", "A"),
                                      u.named("x_R", u.controlled_unit),
                                      "speed_limited",
                                      "current_limited",
                                      "sliding"};
  if (two_mass) {
    columns.insert(columns.end(), {u.named("m_t", "Nm"), u.named("n_M", "rad/s"),
                                   u.named("theta_M", "rad"), "load_stuck"});
  }
  return columns;
}

void trace_values(const TraceRow& r, bool two_mass, const OutputUnits& u,
                  std::vector<double>& out) {
  const auto flag = [](bool b) { return b ? 1.0 : 0.0; };
  out.assign({r.t, r.i * u.current, r.n * u.speed, r.theta * u.position, r.s * u.command,
              r.u * u.voltage, r.u_eq * u.voltage, r.w1 * u.command, r.reference * u.controlled,
              r.e_n * u.command, r.w_n * u.command, r.e_1 * u.command, r.x_R * u.controlled,
              flag(r.speed_limited), flag(r.current_limited), flag(r.sliding)});
  if (two_mass) {  // the motor side and the screw (6.48f)
    out.insert(out.end(),
               {r.m_t * u.torque, r.n_M * u.speed, r.theta_M * u.position, flag(r.load_stuck)});
  }
}

TraceWriter::TraceWriter(const std::filesystem::path& path, bool two_mass, const OutputUnits& units)
    : file_(path), two_mass_(two_mass), units_(units) {
  file_.write(fmt::format("{}\n", fmt::join(trace_columns(two_mass, units_), ",")));
}

// Nine significant digits; a flag's 0 or 1 prints as the integer it is.
void TraceWriter::row(const TraceRow& row) {
  trace_values(row, two_mass_, units_, values_);
  file_.write(fmt::format("{:.9g}\n", fmt::join(values_, ",")));
}

void TraceWriter::close() {
  file_.close();
}

std::filesystem::path plot_data_path(const std::filesystem::path& plot) {
  std::filesystem::path data = plot;
  return data.replace_extension(".plot.csv");
}

std::filesystem::path bound_data_path(const std::filesystem::path& plot) {
  std::filesystem::path data = plot;
  return data.replace_extension(".bound.csv");
}

namespace {

// The trace figure, laid out like the thesis' (figs. 5.34, 6.19): on the left the whole run (θ,
// n, i with w_1, m_t on the two-mass axis, s), on the right a zoom on the switching after the
// step (i with w_1, s, u). Its data are per-unit whatever --units (the command writes them with
// the default units), so each axis names the base it is per-unit of (docs/units.md).

constexpr int kWidth = 1200, kHeight = 900;  // pixels
constexpr double kZoomPeriods =
    6.0;  // bridge periods the zoom shows after the surface, at most before
constexpr double kNoSwitchingZoom = 3e-3;  // s after the step: a bridge that never switched
constexpr double kVoltageMargin = 0.15;    // of u_max: the frame beyond the bridge's ±u_max
constexpr double kMillisecondsUpTo = 2.0;  // s: a longer run's axis is in seconds

// The curves' styles: the reference over the ripple, thicker and red, so that it shows.
constexpr std::string_view kMain = "lines lw 1.2 lc rgb '#1f77b4'";
constexpr std::string_view kMotor = "lines lw 1.2 lc rgb '#2ca02c'";
constexpr std::string_view kRipple = "lines lw 1 lc rgb '#7fb2e5'";
constexpr std::string_view kReference = "steps lw 2.2 lc rgb '#d62728'";
constexpr std::string_view kSetPoint = "lines dt 2 lw 1.5 lc rgb 'black'";
constexpr std::string_view kBridge = "steps lw 1 lc rgb '#444444'";
constexpr std::string_view kTorqueStep = "#8e44ad";
constexpr std::string_view kBound = "lines dt 4 lw 1.8 lc rgb '#ff7f0e'";

// The bound's data file: t (from the run's start), i, n, theta.
constexpr std::array<std::string_view, 4> kBoundColumns{"t", "i", "n", "theta"};

// A column of the plot's data drawn in a style.
struct Curve {
  std::string_view column;  // a per-unit trace column (trace_columns), or of the bound's data
  std::string title;
  std::string_view style;  // gnuplot's "with ..."
  bool bound = false;      // from the bound's data (kBoundColumns)
};

struct Panel {
  std::string ylabel;  // a gnuplot string (double-quoted: may break lines)
  std::vector<Curve> curves;
  std::string yrange = "[*:*]";
};

// A column of panels over one time span [s], drawn in ms or s.
struct TimeAxis {
  double from = 0.0, to = 0.0;
  bool ms = true;
  std::string why;  // what chose the span: a comment in the script
  [[nodiscard]] double scale() const { return ms ? 1e3 : 1.0; }
};

// Where a column of panels goes: its graphs' left and right edges (fractions of the canvas); the
// legend goes right of them.
struct ColumnFrame {
  double left = 0.0, right = 0.0;
};

// A gnuplot string in double quotes, so that a line break in `text` breaks the line.
std::string text(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    out += c == '\n'               ? std::string("\\n")
           : c == '"' || c == '\\' ? std::string{'\\', c}
                                   : std::string(1, c);
  }
  return out + "\"";
}

// The 1-based column of `name` in the plot's data.
std::size_t data_column(const std::vector<std::string>& columns, std::string_view name) {
  const auto at = std::ranges::find(columns, name);
  if (at == columns.end()) {
    throw std::logic_error(fmt::format("the plot's data have no column {}", name));
  }
  return static_cast<std::size_t>(at - columns.begin()) + 1;
}

// θ or n: the controlled side (the load on the two-mass axis), the motor's, and the set point
// where it is of this quantity (θ_c, or n_c for the speed structure).
struct Quantity {
  std::string_view column, motor_column, symbol, base;
};
constexpr Quantity kPosition{"theta", "theta_M", "θ", "Θ_n"};
constexpr Quantity kSpeed{"n", "n_M", "n", "Ω_n"};

Panel side_panel(const SimulationResult& r, const Quantity& q, bool set_point) {
  Panel p{fmt::format("{} [p.u. of {}]", q.symbol, q.base), {}};
  if (r.two_mass) {
    p.curves = {{q.column, fmt::format("{}_L", q.symbol), kMain},
                {q.motor_column, fmt::format("{}_M", q.symbol), kMotor}};
  } else {
    p.curves = {{q.column, std::string(q.symbol), kMain}};
  }
  if (set_point) {
    p.curves.push_back({"reference", fmt::format("set point {}_c", q.symbol), kSetPoint});
  }
  return p;
}

// i, then w_1 drawn over it: in sliding mode i = w_1 / k_i (1.17).
Panel current_panel() {
  return {"i [p.u. of I_n]\nw_1 [p.u. of k_i I_n]",
          {{"i", "i", kRipple}, {"w1", "w_1", kReference}}};
}

Panel switching_law_panel() {
  return {"s [p.u. of k_i I_n]", {{"s", "s", kMain}}};
}

// The whole run: the two-mass axis adds the load's and the motor's sides and m_t's own panel.
std::vector<Panel> overview_panels(const SimulationResult& r) {
  std::vector<Panel> panels = {side_panel(r, kPosition, !r.speed_control),
                               side_panel(r, kSpeed, r.speed_control), current_panel()};
  if (r.two_mass) {
    panels.push_back({"m_t [p.u. of M_n]", {{"m_t", "m_t", kMain}}});  // (6.48f)
  }
  panels.push_back(switching_law_panel());
  return panels;
}

// The switching: u framed beyond ±u_max, so that its levels never lie on the border.
std::vector<Panel> zoom_panels(const SimulationResult& r) {
  const double u_frame = (1.0 + kVoltageMargin) * r.u_max;
  return {current_panel(),
          switching_law_panel(),
          {"u [p.u. of U_n]",
           {{"u", "u", kBridge}},
           fmt::format("[{:.6g}:{:.6g}]", -u_frame, u_frame)}};
}

// The zoom on the switching after the step: from the step (or kZoomPeriods periods of the bridge
// before s first reaches the surface, at the step plus t_hg, if that is later) to kZoomPeriods
// periods after it. The period is that of the run's measured largest switching frequency
// (max_switching_hz, over 1 ms windows), which the design's f_c,max of thesis (1.77) bounds: a
// few periods however fast the bridge switches, where a fixed window was a solid block. A bridge
// that never switched (the ideal loops) gets kNoSwitchingZoom after the step.
TimeAxis zoom_axis(const SimulationResult& r) {
  const double f_c = r.metrics.max_switching_hz;
  const double reached = r.step_time + r.metrics.t_hg_s.value_or(0.0);
  TimeAxis zoom{r.step_time, r.step_time + kNoSwitchingZoom, true,
                fmt::format("the zoom: the bridge never switched, {:g} ms after the step",
                            kNoSwitchingZoom * 1e3)};
  if (f_c > 0.0) {
    const double span = kZoomPeriods / f_c;
    zoom = {std::max(r.step_time, reached - span), reached + span, true,
            fmt::format("the zoom: {:g} periods of the bridge at its measured largest switching "
                        "frequency f_c = {:.0f} Hz after s reached the surface (t_hg), at most as "
                        "long before",
                        kZoomPeriods, f_c)};
  }
  zoom.to = std::min(zoom.to, r.metrics.sim_seconds);
  return zoom;
}

// The changes of the resistant torque inside the axis (one from t = 0 is no step), a vertical
// line each; `labelled`: with the torque it steps to, above the graph, clear of the data.
std::string torque_steps(const SimulationResult& r, const TimeAxis& t, bool labelled) {
  std::string gp;
  for (const auto& step : r.resistant_torque) {
    if (step.t <= 0.0 || step.t < t.from || step.t > t.to) {
      continue;
    }
    const double x = step.t * t.scale();
    gp += fmt::format(
        "set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 3 lw 1.5 lc rgb '{1}' "
        "front\n",
        x, kTorqueStep);
    if (labelled) {
      gp += fmt::format(
          "set label 'm_r = {:.4g}' at {:.9g}, graph 1 center offset 0,0.7 tc rgb '{}'\n",
          step.value, x, kTorqueStep);
    }
  }
  return gp;
}

// What every panel reads: the run and its plot's data.
struct Figure {
  const SimulationResult& r;
  std::string data;  // the data file, quoted
  std::vector<std::string> columns;
  std::string bound_data;  // the bound's, quoted; empty: none
};

// The curves of a panel, each a column of the data against the time in the axis' unit.
std::string curves(const Figure& f, const Panel& p, const TimeAxis& t) {
  std::vector<std::string> plots;
  for (const Curve& c : p.curves) {
    const std::size_t column =
        c.bound ? static_cast<std::size_t>(std::ranges::find(kBoundColumns, c.column) -
                                           kBoundColumns.begin()) +
                      1
                : data_column(f.columns, c.column);
    plots.push_back(fmt::format("{} skip 1 using ($1*{:g}):{} with {} title {}",
                                c.bound ? f.bound_data : f.data, t.scale(), column, c.style,
                                text(c.title)));
  }
  return fmt::format("plot {}\n", fmt::join(plots, ", \\\n     "));
}

// A column of panels, stacked between the title and the bottom: each its graph, a time label of
// its own, the legend outside the data, right of the graph, and the torque steps (labelled on the
// first).
std::string column_script(const Figure& f, const std::vector<Panel>& panels, const TimeAxis& t,
                          const ColumnFrame& frame) {
  constexpr double kTop = 0.93;                  // below the title
  constexpr double kTimeLabel = 50.0 / kHeight;  // the tics and the label under each graph
  constexpr double kGap = 12.0 / kHeight;
  constexpr double kKeyGap = 8.0 / kWidth;  // the legend, right of the graph
  const double height = kTop / static_cast<double>(panels.size());
  std::string gp = fmt::format("# {}\n", t.why);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const double top = kTop - static_cast<double>(k) * height;
    gp += fmt::format(
        "set lmargin at screen {0:.4f}\nset rmargin at screen {1:.4f}\n"
        "set tmargin at screen {2:.4f}\nset bmargin at screen {3:.4f}\n"
        "set key at screen {4:.4f}, screen {2:.4f} left top Left reverse samplen 2\n"
        "set xrange [{5:.9g}:{6:.9g}]\nset xlabel 't [{7}]'\nset ylabel {8}\nset yrange {9}\n",
        frame.left, frame.right, top - kGap, top - height + kTimeLabel, frame.right + kKeyGap,
        t.from * t.scale(), t.to * t.scale(), t.ms ? "ms" : "s", text(panels[k].ylabel),
        panels[k].yrange);
    gp += torque_steps(f.r, t, k == 0) + curves(f, panels[k], t) + "unset arrow\nunset label\n";
  }
  return gp;
}

// The bound's profile written for the plot, from the run's step time.
void write_bound_data(const std::filesystem::path& path, const SimulationResult& r,
                      const BoundOverlay& bound) {
  std::string csv = fmt::format("{}\n", fmt::join(kBoundColumns, ","));
  for (const auto& s : bound.profile) {
    csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", r.step_time + s.t, s.i, s.n, s.theta);
  }
  io::write_file(path, csv);
}

// The overview's panels with the bound dashed over theta, n and i.
std::vector<Panel> with_bound(std::vector<Panel> panels, const std::string& title) {
  for (std::size_t k = 0; k < 3 && k < panels.size(); ++k) {
    panels[k].curves.push_back({kBoundColumns[k == 0 ? 3 : k == 1 ? 2 : 1], title, kBound, true});
  }
  return panels;
}

}  // namespace

void write_plot(const std::filesystem::path& path, const SimulationResult& r,
                const std::string& title, const std::optional<BoundOverlay>& bound) {
  Figure figure{r, plot::quote(plot_data_path(path)), trace_columns(r.two_mass), {}};
  std::vector<Panel> overview = overview_panels(r);
  if (bound && !bound->profile.empty()) {
    write_bound_data(bound_data_path(path), r, *bound);
    figure.bound_data = plot::quote(bound_data_path(path));
    overview = with_bound(std::move(overview), bound->title);
  }
  const double end = r.metrics.sim_seconds;
  const TimeAxis run{0.0, end, end <= kMillisecondsUpTo, "the whole run"};
  const TimeAxis zoom = zoom_axis(r);
  for (const auto& [format, file] : plot::outputs_for(path)) {
    const std::filesystem::path script = plot::script_for(file);
    const std::string gp = fmt::format(
        "{}set encoding utf8\nset output {}\n"
        "set datafile separator ','\nset grid\nset offsets 0, 0, graph 0.05, graph 0.05\n"
        "set multiplot title {} noenhanced\n{}{}unset multiplot\n",
        plot::terminal(format, kWidth, kHeight), plot::quote(file), plot::quote(title),
        column_script(figure, overview, run, {0.07, 0.43}),
        column_script(figure, zoom_panels(r), zoom, {0.615, 0.875}));
    io::write_file(script, gp);
    plot::run(script);
  }
}

nlohmann::json result_json(const SimulationResult& r) {
  nlohmann::json j = metrics_json(r.metrics);
  j["outcome"] = name_of(outcome_of(r));
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& f : r.faults) {
    faults.push_back({{"t_s", f.t}, {"code", static_cast<int>(f.code)}, {"name", name_of(f.code)}});
  }
  j["faults"] = faults;
  j["final_state"] =
      r.final_state ? nlohmann::json(name_of(*r.final_state)) : nlohmann::json(nullptr);
  if (r.abort_time) {
    j["abort_reason"] = r.abort_reason;
    j["abort_t_s"] = *r.abort_time;
  }
  return j;
}

std::vector<io::NamedPath> plot_files(const std::filesystem::path& path) {
  std::filesystem::path data = path;
  data.replace_extension(".plot.csv");
  std::vector<io::NamedPath> files = plot::figure_files(path);
  files.insert(files.begin(), {"--plot's data", data});
  files.insert(files.begin() + 1, {"--plot's time-optimal bound", bound_data_path(path)});
  return files;
}

namespace {

// The time-optimal bound's line: its time and model, and the in-position time's ratio to it.
std::string bound_text(const nlohmann::json& info) {
  const auto bound = info.find("time_optimal_bound_s");
  if (bound == info.end() || bound->is_null()) {
    const auto model = info.find("time_optimal_bound_model");
    return model != info.end() && model->is_string() ? model->get<std::string>()
                                                     : std::string("none (a speed structure)");
  }
  const auto& ratio = info["time_optimal_ratio"];
  return fmt::format("{:.1f} ms ({}); {}", bound->get<double>() * 1e3,
                     info["time_optimal_bound_model"].get<std::string>(),
                     ratio.is_null()
                         ? std::string("not in position")
                         : fmt::format("in position at {:.3f} x it", ratio.get<double>()));
}

}  // namespace

std::string metrics_text(const SimulationResult& r, const nlohmann::json& info,
                         const std::string& command, const OutputUnits& u) {
  const Metrics& m = r.metrics;
  // In SI a value shows its unit; per-unit none.
  const auto in = [&u](double value, double scale, std::string_view unit) {
    return u.si ? fmt::format("{:.4g} {}", value * scale, unit) : fmt::format("{:.4g}", value);
  };
  const auto error = [&](std::optional<double> value) {
    return value ? in(*value, u.controlled, u.controlled_unit) : std::string("not reached");
  };
  return fmt::format(
      "slimo {}: {} {}, step {}, T_E = {:.4g} ms\n"
      "  outcome            {}\n"
      "  rise time          {}\n"
      "  overshoot          {}\n"
      "  settling (2 %)     {}\n"
      "  in position        {}\n"
      "  time-optimal bound {}\n"
      "  t_hg               {}\n"
      "  max switching      {:.0f} Hz, current ripple {}\n"
      "  current-limit reversals {}\n"
      "  peak current {}, peak speed {}, final error {} (RMS {})\n"
      "  load stick-slip transitions {}, largest deviation after a torque step {}\n"
      "  {:.3g} s simulated in {:.3g} s ({:.0f} x real time)\n",
      command, info["mode"].get<std::string>(), info["structure"].get<std::string>(),
      in(info["step"].get<double>(), u.controlled, u.controlled_unit),
      info["te"].get<double>() * 1e3, outcome_text(r), milliseconds(m.rise_time_s),
      figure(m.overshoot_pct, " %"), milliseconds(m.settling_time_s),
      milliseconds(m.in_position_time_s), bound_text(info), milliseconds(m.t_hg_s),
      m.max_switching_hz,
      m.current_ripple ? in(*m.current_ripple, u.current, "A") + " peak to peak"
                       : std::string("not reached"),
      m.current_limit_reversals, in(m.peak_current, u.current, "A"),
      in(m.peak_speed, u.speed, "rad/s"), error(m.final_error), error(m.final_error_rms),
      m.load_stick_slip_transitions,
      m.torque_step_peak_deviation ? error(m.torque_step_peak_deviation)
                                   : std::string("not reached (no torque step in the run)"),
      m.sim_seconds, m.wall_seconds, m.wall_seconds > 0 ? m.sim_seconds / m.wall_seconds : 0.0);
}

}  // namespace slimo::sil
