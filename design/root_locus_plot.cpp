#include "design/root_locus_plot.hpp"

#include <sstream>

#include "design/sweep_table.hpp"
#include "io/output_file.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::design {

namespace {

// What the colour shows: the parameter's value, or the gain's factor.
std::string colour_label(const SweepGrid& grid) {
  return grid.parameter ? grid.parameter->name : grid.gain->name + " factor";
}

}  // namespace

void write_root_locus_plot(const std::filesystem::path& plot, const std::filesystem::path& csv,
                           const SweepGrid& grid, const std::string& title) {
  using plot::quote;
  const std::size_t re_column = sweep_columns(grid).size() - 1;  // 1-based: re, then im
  for (const auto& [format, file] : plot::outputs_for(plot)) {
    const std::filesystem::path script = plot::script_for(file);
    std::ostringstream gp;
    gp << plot::terminal(format, 1000, 800) << "set output " << quote(file) << "\n"
       << "set datafile separator ','\nset grid\nset key off\n"
       << "set title " << quote(title) << " noenhanced\n"
       << "set xlabel 'Re s [rad/s]'\nset ylabel 'Im s [rad/s]'\n"
       << "set cblabel " << quote(colour_label(grid)) << " noenhanced\n"
       << "set palette rgbformulae 33,13,10\n"
       // The imaginary axis: poles to its right are unstable.
       << "set arrow from 0, graph 0 to 0, graph 1 nohead lc rgb '#cc0000' lw 1.5 front\n"
       << "plot " << quote(csv) << " skip 1 using " << re_column << ":" << re_column + 1
       << ":2 with points pt 7 ps 0.5 lc palette\n";
    io::write_file(script, gp.str());
    plot::run(script);
  }
}

std::vector<io::NamedPath> root_locus_files(const std::filesystem::path& plot) {
  return plot::figure_files(plot);
}

}  // namespace slimo::design
