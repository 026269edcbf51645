#include "sil/sil_outputs.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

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

void write_plot(const std::filesystem::path& path, const SimulationResult& r,
                const std::string& title) {
  const std::filesystem::path data = plot_data_path(path);
  using plot::quote;
  const double zoom_end = r.step_time + 3e-3;
  for (const auto& [format, file] : plot::outputs_for(path)) {
    const std::filesystem::path script = plot::script_for(file);
    std::ostringstream gp;
    gp << plot::terminal(format, 1000, 1200);
    gp << "set output " << quote(file) << "\n"
       << "set datafile separator ','\nset key top right\nset grid\n"
       << "set multiplot layout 5,1 title " << quote(title) << "\n"
       << "set ylabel 'theta'\nplot " << quote(data)
       << (r.two_mass ? " using 1:4 with lines title 'theta_L', '' using 1:19 with lines "
                        "title 'theta_M', '' using 1:9 with lines dt 2 title 'theta_c'\n"
                      : " using 1:4 with lines title 'theta', '' using 1:9 with lines dt 2 "
                        "title 'theta_c'\n")
       << "set ylabel 'n'\nplot " << quote(data)
       << (r.two_mass ? " using 1:3 with lines title 'n_L', '' using 1:18 with lines title 'n_M'\n"
                      : " using 1:3 with lines title 'n'\n")
       << "set ylabel 'i, w_1'\nplot " << quote(data)
       << " using 1:2 with lines title 'i', '' using 1:8 with steps title 'w_1'"
       << (r.two_mass ? ", '' using 1:17 with lines title 'm_t'\n" : "\n")
       << "set ylabel 's'\nplot " << quote(data) << " using 1:5 with lines title 's'\n"
       << "set xlabel 't [s]'\nset ylabel 'zoom: i, s'\nset xrange [" << r.step_time << ":"
       << zoom_end << "]\nplot " << quote(data)
       << " using 1:2 with lines title 'i', '' using 1:5 with lines title 's', '' using 1:6 with "
          "steps title 'u'\n"
       << "unset multiplot\n";
    io::write_file(script, gp.str());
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
  return files;
}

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
      "  t_hg               {}\n"
      "  max switching      {:.0f} Hz\n"
      "  current-limit reversals {}\n"
      "  peak current {}, peak speed {}, final error {} (RMS {})\n"
      "  load stick-slip transitions {}, largest deviation after a torque step {}\n"
      "  {:.3g} s simulated in {:.3g} s ({:.0f} x real time)\n",
      command, info["mode"].get<std::string>(), info["structure"].get<std::string>(),
      in(info["step"].get<double>(), u.controlled, u.controlled_unit),
      info["te"].get<double>() * 1e3, outcome_text(r), milliseconds(m.rise_time_s),
      figure(m.overshoot_pct, " %"), milliseconds(m.settling_time_s),
      milliseconds(m.in_position_time_s), milliseconds(m.t_hg_s), m.max_switching_hz,
      m.current_limit_reversals, in(m.peak_current, u.current, "A"),
      in(m.peak_speed, u.speed, "rad/s"), error(m.final_error), error(m.final_error_rms),
      m.load_stick_slip_transitions,
      m.torque_step_peak_deviation ? error(m.torque_step_peak_deviation)
                                   : std::string("not reached (no torque step in the run)"),
      m.sim_seconds, m.wall_seconds, m.wall_seconds > 0 ? m.sim_seconds / m.wall_seconds : 0.0);
}

}  // namespace slimo::sil
