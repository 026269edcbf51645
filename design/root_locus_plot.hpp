// The root locus of a sensitivity sweep (thesis figs 6.10-6.27): the poles in the s plane,
// coloured by the grid value, the imaginary axis (the stability limit) marked.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "design/sensitivity_sweep.hpp"
#include "io/output_paths.hpp"

namespace slimo::design {

// Renders the table `csv` (sweep_table.hpp) with gnuplot to the files plot::outputs_for(plot)
// names (plot::figure_files lists them with their scripts). Throws std::runtime_error when
// gnuplot fails.
void write_root_locus_plot(const std::filesystem::path& plot, const std::filesystem::path& csv,
                           const SweepGrid& grid, const std::string& title);

// The files write_root_locus_plot(plot) writes, for io::check_distinct (throws
// std::invalid_argument for a name of no figure format).
[[nodiscard]] std::vector<io::NamedPath> root_locus_files(const std::filesystem::path& plot);

}  // namespace slimo::design
