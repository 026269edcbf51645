#include "identification/identification_plot.hpp"

#include <cmath>

#include <fmt/format.h>

#include "io/output_file.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::identification {

namespace {

constexpr int kWidth = 1100, kHeight = 700;
constexpr int kWideWidth = 1600;

std::filesystem::path data_path(const std::filesystem::path& path, const char* extension) {
  std::filesystem::path data = path;
  return data.replace_extension(extension);
}

std::string counts(const std::vector<double>& model, std::size_t k) {
  const bool fitted = k < model.size() && !std::isnan(model[k]);
  return fitted ? fmt::format("{:.3f}", model[k]) : std::string();
}

void write_data(const std::filesystem::path& path, const ExperimentRecord& r,
                const IdentificationFigure& f) {
  io::OutputFile out(path);
  out.write(f.two_mass() ? "t_s,motor_counts,model_counts,w1,load_counts,model_load_counts\n"
                         : "t_s,motor_counts,model_counts,w1\n");
  for (std::size_t k = 0; k < r.size(); ++k) {
    out.write(fmt::format("{:.6f},{},{},{:.6g}", static_cast<double>(k) * r.T_E, r.motor[k],
                          counts(f.model_motor, k), r.w1[k]));
    out.write(f.two_mass() ? fmt::format(",{},{}\n", r.load[k], counts(f.model_load, k)) : "\n");
  }
  out.close();
}

double decibels(double magnitude) {
  return 20.0 * std::log10(magnitude);
}

void write_response(const std::filesystem::path& path, const IdentificationFigure& f) {
  io::OutputFile out(path);
  out.write(
      "f_Hz,motor_magnitude_dB,model_motor_magnitude_dB,motor_phase_deg,model_motor_phase_deg,"
      "load_magnitude_dB,model_load_magnitude_dB,load_phase_deg,model_load_phase_deg\n");
  for (std::size_t b = 0; b < f.motor_response.size() && b < f.load_response.size(); ++b) {
    const FrequencyPoint& m = f.motor_response[b];
    const FrequencyPoint& l = f.load_response[b];
    out.write(fmt::format("{:.6g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g}\n", m.f,
                          decibels(m.measured_magnitude), decibels(m.model_magnitude),
                          m.measured_phase, m.model_phase, decibels(l.measured_magnitude),
                          decibels(l.model_magnitude), l.measured_phase, l.model_phase));
  }
  out.close();
}

// The time panels: the counts against the model's, and w_1.
std::string time_panels(const IdentificationFigure& f, const std::string& data) {
  std::string gp = fmt::format(
      "set ylabel 'encoder [counts]'\nset format x ''\nset xlabel ''\n"
      "plot {0} using 1:2 with steps lw 1 lc rgb '#1f77b4' title 'motor, measured', '' using "
      "1:3 with lines lw 2 lc rgb '#d62728' title 'motor, model'",
      data);
  if (f.two_mass()) {
    gp +=
        ", '' using 1:5 with steps lw 1 lc rgb '#9467bd' title 'load, measured', '' using 1:6 "
        "with lines lw 2 lc rgb '#ff7f0e' title 'load, model'";
  }
  gp += fmt::format(
      "\nset format x '%g'\nset xlabel 't [s]'\nset ylabel 'w_1 [per-unit]' noenhanced\n"
      "plot {} using 1:4 with steps lc rgb '#2ca02c' title 'w_1 the drive applied'\n",
      data);
  return gp;
}

// The frequency response's panels: magnitude and phase, measured points and model lines.
std::string response_panels(const std::string& response) {
  return fmt::format(
      "set logscale x\nset autoscale xfix\nset format x ''\nset xlabel ''\n"
      "set ylabel '|theta / phi i| [dB]' noenhanced\n"
      "plot {0} using 1:2 with points pt 7 ps 0.5 lc rgb '#1f77b4' title 'motor, measured', '' "
      "using 1:3 with lines lw 2 lc rgb '#d62728' title 'motor, model', '' using 1:6 with "
      "points pt 7 ps 0.5 lc rgb '#9467bd' title 'load, measured', '' using 1:7 with lines lw 2 "
      "lc rgb '#ff7f0e' title 'load, model'\n"
      "set format x '%g'\nset xlabel 'f [Hz]'\nset ylabel 'phase [deg]'\n"
      // the phase where an encoder's response is down in its quantization wanders: kept in view
      "set yrange [-900:180]\nset ytics 180\n"
      "plot {0} using 1:4 with points pt 7 ps 0.5 lc rgb '#1f77b4' title 'motor, measured', '' "
      "using 1:5 with lines lw 2 lc rgb '#d62728' title 'motor, model', '' using 1:8 with "
      "points pt 7 ps 0.5 lc rgb '#9467bd' title 'load, measured', '' using 1:9 with lines lw 2 "
      "lc rgb '#ff7f0e' title 'load, model'\nunset logscale x\nset autoscale\n",
      response);
}

}  // namespace

std::vector<io::NamedPath> identification_plot_files(const std::filesystem::path& path,
                                                     bool two_mass) {
  std::vector<io::NamedPath> files = plot::figure_files(path);
  files.insert(files.begin(), {"--plot's data", data_path(path, ".plot.csv")});
  if (two_mass) {
    files.insert(files.begin() + 1, {"--plot's frequency response", data_path(path, ".frf.csv")});
  }
  return files;
}

void write_identification_plot(const std::filesystem::path& path, const ExperimentRecord& r,
                               const IdentificationFigure& figure) {
  const std::filesystem::path data = data_path(path, ".plot.csv");
  write_data(data, r, figure);
  const bool response = !figure.motor_response.empty();
  const std::filesystem::path frf = data_path(path, ".frf.csv");
  if (response) {
    write_response(frf, figure);
  }
  for (const auto& [format, file] : plot::outputs_for(path)) {
    const std::filesystem::path script = plot::script_for(file);
    std::string gp = fmt::format(
        "{}set encoding utf8\nset output {}\nset datafile separator ','\nset datafile "
        "missing ''\nset grid\nset key top right\n",
        plot::terminal(format, response ? kWideWidth : kWidth, kHeight), plot::quote(file));
    if (response) {  // columns: the time panels left, the frequency response's right
      gp += fmt::format("set multiplot layout 2,2 columnsfirst title {} noenhanced\n",
                        plot::quote(figure.title)) +
            time_panels(figure, plot::quote(data)) + response_panels(plot::quote(frf));
    } else {
      gp +=
          fmt::format("set multiplot layout 2,1 title {} noenhanced\n", plot::quote(figure.title)) +
          time_panels(figure, plot::quote(data));
    }
    gp += "unset multiplot\n";
    io::write_file(script, gp);
    plot::run(script);
  }
}

}  // namespace slimo::identification
