#include "campaign/campaign_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "io/output_file.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::campaign {

namespace {

constexpr int kWidth = 1100, kHeight = 520;
constexpr std::size_t kBins = 30;

std::filesystem::path data_path(const std::filesystem::path& path) {
  std::filesystem::path data = path;
  return data.replace_extension(".plot.csv");
}

// x,y,value per cell of the first two axes, a blank line after each x (gnuplot's grid).
std::string heat_map_data(const CampaignPlan& plan, const std::vector<double>& values) {
  const std::size_t nx = plan.grid[0].size, ny = plan.grid[1].size;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> worst(nx * ny, nan);
  for (std::size_t run = 0; run < values.size(); ++run) {
    double& cell = worst[plan.grid_index(run, 0) * ny + plan.grid_index(run, 1)];
    if (!std::isnan(values[run]) && (std::isnan(cell) || values[run] > cell)) {
      cell = values[run];
    }
  }
  std::string data;
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t j = 0; j < ny; ++j) {
      const double v = worst[i * ny + j];
      data += fmt::format("{:.12g},{:.12g},{}\n", plan.grid[0].value(i), plan.grid[1].value(j),
                          std::isnan(v) ? std::string("NaN") : fmt::format("{:.9g}", v));
    }
    data += "\n";
  }
  return data;
}

// value,ecdf for the sorted values; the histogram bins it with gnuplot's smooth frequency.
std::string distribution_data(std::vector<double> sorted) {
  std::string data;
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    data += fmt::format("{:.9g},{:.9g}\n", sorted[k],
                        static_cast<double>(k + 1) / static_cast<double>(sorted.size()));
  }
  return data;
}

std::string heat_map_script(const CampaignPlan& plan, const std::string& data,
                            const std::string& metric) {
  return fmt::format(
      "set xlabel {} noenhanced\nset ylabel {} noenhanced\nset cblabel {} noenhanced\n"
      "set view map\nset palette rgbformulae 22,13,-31\nset datafile missing 'NaN'\n"
      "plot {} using 1:2:3 {} notitle\n",
      plot::quote(plan.grid[0].name), plot::quote(plan.grid[1].name),
      plot::quote(metric + " (worst of the cell; blank: none reached)"), data,
      // An image needs two values on each axis; a single row or column is drawn as squares.
      plan.grid[0].size >= 2 && plan.grid[1].size >= 2
          ? "with image"
          : "with points pointtype 5 pointsize 4 palette");
}

std::string distribution_script(const std::vector<double>& sorted, const std::string& data,
                                const std::string& metric) {
  const double lo = sorted.front(), hi = sorted.back();
  const double width = hi > lo ? (hi - lo) / kBins : std::max(std::abs(lo), 1.0) * 1e-3;
  return fmt::format(
      "{4}set multiplot layout 1,2\n"
      "set xlabel {0} noenhanced\nset ylabel 'runs'\nset style fill solid 0.6\nset boxwidth "
      "{2:.17g}\n"
      "bin(x) = {1:.17g} + {2:.17g} * (floor((x - {1:.17g}) / {2:.17g}) + 0.5)\n"
      "plot {3} using (bin($1)):(1.0) smooth frequency with boxes title 'histogram'\n"
      "set ylabel 'share of the runs at or below'\nset yrange [0:1]\n"
      "plot {3} using 1:2 with steps title 'empirical distribution'\n"
      "unset multiplot\n",
      plot::quote(metric), lo, width, data,
      // Every run at one value: a range around it (gnuplot warns of an empty one).
      hi > lo ? std::string()
              : fmt::format("set xrange [{:.17g}:{:.17g}]\n", lo - 15 * width, hi + 15 * width));
}

}  // namespace

void write_campaign_plot(const std::filesystem::path& path, const CampaignPlan& plan,
                         const std::vector<double>& values, const std::string& metric,
                         const std::string& title) {
  const bool heat_map = plan.grid.size() >= 2;
  std::vector<double> sorted;
  std::ranges::copy_if(values, std::back_inserter(sorted), [](double v) { return !std::isnan(v); });
  std::ranges::sort(sorted);
  if (!heat_map && sorted.empty()) {
    throw std::runtime_error(
        fmt::format("--plot {}: no run reached {}, so there is nothing to draw (the summary "
                    "says how the runs ended)",
                    path.string(), metric));
  }
  const std::filesystem::path data = data_path(path);
  io::write_file(data, heat_map ? heat_map_data(plan, values) : distribution_data(sorted));
  const std::string body = heat_map ? heat_map_script(plan, plot::quote(data), metric)
                                    : distribution_script(sorted, plot::quote(data), metric);
  for (const auto& [format, file] : plot::outputs_for(path)) {
    const std::filesystem::path script = plot::script_for(file);
    io::write_file(script, fmt::format("{}set encoding utf8\nset output {}\nset datafile "
                                       "separator ','\nset grid\nset title {} noenhanced\n{}",
                                       plot::terminal(format, kWidth, kHeight), plot::quote(file),
                                       plot::quote(title), body));
    plot::run(script);
  }
}

std::vector<io::NamedPath> campaign_plot_files(const std::filesystem::path& path) {
  std::vector<io::NamedPath> files = plot::figure_files(path);
  files.insert(files.begin(), {"--plot's data", data_path(path)});
  return files;
}

}  // namespace slimo::campaign
