#include "identification/identification_plot.hpp"

#include <cmath>

#include <fmt/format.h>

#include "io/output_file.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::identification {

namespace {

constexpr int kWidth = 1100, kHeight = 700;

std::filesystem::path data_path(const std::filesystem::path& path) {
  std::filesystem::path data = path;
  return data.replace_extension(".plot.csv");
}

void write_data(const std::filesystem::path& path, const ExperimentRecord& r,
                const std::vector<double>& model) {
  io::OutputFile out(path);
  out.write("t_s,motor_counts,model_counts,w1\n");
  for (std::size_t k = 0; k < r.size(); ++k) {
    const bool fitted = k < model.size() && !std::isnan(model[k]);
    out.write(fmt::format("{:.6f},{},{},{:.6g}\n", static_cast<double>(k) * r.T_E, r.motor[k],
                          fitted ? fmt::format("{:.3f}", model[k]) : std::string(), r.w1[k]));
  }
  out.close();
}

}  // namespace

std::vector<io::NamedPath> identification_plot_files(const std::filesystem::path& path) {
  std::vector<io::NamedPath> files = plot::figure_files(path);
  files.insert(files.begin(), {"--plot's data", data_path(path)});
  return files;
}

void write_identification_plot(const std::filesystem::path& path, const ExperimentRecord& r,
                               const std::vector<double>& model_counts, const std::string& title) {
  const std::filesystem::path data = data_path(path);
  write_data(data, r, model_counts);
  for (const auto& [format, file] : plot::outputs_for(path)) {
    const std::filesystem::path script = plot::script_for(file);
    const std::string gp = fmt::format(
        "{}set encoding utf8\nset output {}\nset datafile separator ','\nset datafile "
        "missing ''\nset grid\nset key top right\nset multiplot layout 2,1 title {} noenhanced\n"
        "set ylabel 'motor encoder [counts]'\nset format x ''\n"
        "plot {} using 1:2 with steps lw 1 lc rgb '#1f77b4' title 'measured', '' using 1:3 with "
        "lines lw 2 lc rgb '#d62728' title 'model (each fitted run)'\n"
        "set format x '%g'\nset xlabel 't [s]'\nset ylabel 'w_1 [per-unit]' noenhanced\n"
        "plot {} using 1:4 with steps lc rgb '#2ca02c' title 'w_1 the drive applied'\n"
        "unset multiplot\n",
        plot::terminal(format, kWidth, kHeight), plot::quote(file), plot::quote(title),
        plot::quote(data), plot::quote(data));
    io::write_file(script, gp);
    plot::run(script);
  }
}

}  // namespace slimo::identification
