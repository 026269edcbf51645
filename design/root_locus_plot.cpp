#include "design/root_locus_plot.hpp"

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "design/sweep_table.hpp"
#include "io/output_file.hpp"
#include "plant_models/plant_parameters.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::design {

namespace {

// A colour bar's label: the parameter with its unit, or the gain's factor.
std::string parameter_label(const GridAxis& axis) {
  for (const auto& d : plant_models::parameter_descriptors()) {
    if (d.name == axis.name) {
      return d.unit == "1" ? fmt::format("{} (per-unit)", axis.name)
                           : fmt::format("{} [{}]", axis.name, d.unit);
    }
  }
  return axis.name;
}

// One panel a grid axis: each colours the same poles by its own coordinate (a 2-D sweep has
// two), so that neither axis is hidden. Each: the CSV column (1-based) and the bar's label.
std::vector<std::pair<std::size_t, std::string>> colourings(const SweepGrid& grid) {
  std::vector<std::pair<std::size_t, std::string>> out;
  if (grid.parameter) {
    out.emplace_back(2, parameter_label(*grid.parameter));
  }
  if (grid.gain) {
    out.emplace_back(grid.parameter ? 3 : 2, grid.gain->name + " factor (1 = the design)");
  }
  return out;
}

// The frame: every pole and the imaginary axis inside it, with a margin of 8 % of the span
// (gnuplot's own range would put the poles of the extremes and the axis Re s = 0 on the
// border).
std::string frame_around_the_poles(const std::filesystem::path& csv, std::size_t re_column) {
  return fmt::format(
      "stats {} skip 1 using {}:{} nooutput\n"
      "x_lo = STATS_min_x < 0 ? STATS_min_x : 0; x_hi = STATS_max_x > 0 ? STATS_max_x : 0\n"
      "y_lo = STATS_min_y; y_hi = STATS_max_y\n"
      "dx = (x_hi - x_lo) > 0 ? 0.08 * (x_hi - x_lo) : 1\n"
      "dy = (y_hi - y_lo) > 0 ? 0.08 * (y_hi - y_lo) : 1\n"
      "set xrange [x_lo - dx : x_hi + dx]\nset yrange [y_lo - dy : y_hi + dy]\n",
      plot::quote(csv), re_column, re_column + 1);
}

}  // namespace

void write_root_locus_plot(const std::filesystem::path& plot, const std::filesystem::path& csv,
                           const SweepGrid& grid, const std::string& title) {
  using plot::quote;
  const std::size_t re_column = sweep_columns(grid).size() - 1;  // 1-based: re, then im
  const auto panels = colourings(grid);
  const int width = panels.size() > 1 ? 1600 : 1000;
  for (const auto& [format, file] : plot::outputs_for(plot)) {
    const std::filesystem::path script = plot::script_for(file);
    std::ostringstream gp;
    gp << plot::terminal(format, width, 800) << "set output " << quote(file) << "\n"
       << "set datafile separator ','\nset grid\nset key off\n"
       << frame_around_the_poles(csv, re_column)
       << "set xlabel 'Re s [rad/s]'\nset ylabel 'Im s [rad/s]'\n"
       << "set palette rgbformulae 33,13,10\n"
       // The imaginary axis: poles to its right are unstable.
       << "set arrow from 0, graph 0 to 0, graph 1 nohead lc rgb '#cc0000' lw 1.5 front\n"
       << "set multiplot layout 1," << panels.size() << " title " << quote(title)
       << " noenhanced\n";
    for (const auto& [column, label] : panels) {
      gp << "set cblabel " << quote(label) << " noenhanced\n"
         << "plot " << quote(csv) << " skip 1 using " << re_column << ":" << re_column + 1 << ":"
         << column << " with points pt 7 ps 0.5 lc palette\n";
    }
    gp << "unset multiplot\n";
    io::write_file(script, gp.str());
    plot::run(script);
  }
}

std::vector<io::NamedPath> root_locus_files(const std::filesystem::path& plot) {
  return plot::figure_files(plot);
}

}  // namespace slimo::design
