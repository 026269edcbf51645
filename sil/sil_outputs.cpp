#include "sil/sil_outputs.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/output_file.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::sil {

namespace {

void write_rows(std::ostream& out, const SimulationResult& r, bool header) {
  if (header) {
    out << "t,i,n,theta,s,u,u_eq,w1,reference,e_n,w_n,e_1,x_R,speed_limited,current_limited,"
           "sliding"
        << (r.two_mass ? ",m_t,n_M,theta_M,load_stuck\n" : "\n");
  }
  for (const auto& row : r.trace) {
    out << fmt::format(
        "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
        "{:.9g},{:.9g},{:.9g},{:d},{:d},{:d}",
        row.t, row.i, row.n, row.theta, row.s, row.u, row.u_eq, row.w1, row.reference, row.e_n,
        row.w_n, row.e_1, row.x_R, static_cast<int>(row.speed_limited),
        static_cast<int>(row.current_limited), static_cast<int>(row.sliding));
    if (r.two_mass) {  // the motor side and the screw (6.48f)
      out << fmt::format(",{:.9g},{:.9g},{:.9g},{:d}", row.m_t, row.n_M, row.theta_M,
                         static_cast<int>(row.load_stuck));
    }
    out << "\n";
  }
}

}  // namespace

void write_trace_csv(const std::filesystem::path& path, const SimulationResult& r) {
  std::ofstream out(path);
  write_rows(out, r, true);
  if (!out) {
    throw std::runtime_error(fmt::format("{}: cannot write the trace", path.string()));
  }
}

void write_plot(const std::filesystem::path& path, const SimulationResult& r,
                const std::string& title) {
  std::filesystem::path data = path;
  data.replace_extension(".plot.csv");
  write_trace_csv(data, r);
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

std::vector<io::NamedPath> plot_files(const std::filesystem::path& path) {
  std::filesystem::path data = path;
  data.replace_extension(".plot.csv");
  std::vector<io::NamedPath> files = {{"--plot's data", data}};
  for (const auto& [format, file] : plot::outputs_for(path)) {
    files.push_back({"--plot", file});
    const std::filesystem::path script = plot::script_for(file);
    if (std::ranges::none_of(files, [&](const auto& f) { return f.path == script; })) {
      files.push_back({"--plot's script", script});  // FILE.png and FILE.svg share FILE.gp
    }
  }
  return files;
}

std::string metrics_text(const Metrics& m, const nlohmann::json& info, const std::string& command) {
  return fmt::format(
      "slimo {}: {} {}, step {}, T_E = {} ms\n"
      "  rise time          {:.4g} ms\n"
      "  overshoot          {:.4g} %\n"
      "  settling (2 %)     {:.4g} ms\n"
      "  in position        {:.4g} ms\n"
      "  t_hg               {:.4g} ms\n"
      "  max switching      {:.0f} Hz\n"
      "  current-limit reversals {}\n"
      "  peak current {:.4g}, peak speed {:.4g}, final error {:.3g} (RMS {:.3g})\n"
      "  load stick-slip transitions {}, largest deviation after a torque step {:.3g}\n"
      "  {:.3g} s simulated in {:.3g} s ({:.0f} x real time)\n",
      command, info["mode"].get<std::string>(), info["structure"].get<std::string>(),
      info["step"].get<double>(), info["te"].get<double>() * 1e3, m.rise_time_s * 1e3,
      m.overshoot_pct, m.settling_time_s * 1e3, m.in_position_time_s * 1e3, m.t_hg_s * 1e3,
      m.max_switching_hz, m.current_limit_reversals, m.peak_current, m.peak_speed, m.final_error,
      m.final_error_rms, m.load_stick_slip_transitions, m.torque_step_peak_deviation, m.sim_seconds,
      m.wall_seconds, m.wall_seconds > 0 ? m.sim_seconds / m.wall_seconds : 0.0);
}

}  // namespace slimo::sil
