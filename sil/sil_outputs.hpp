// The outputs of a SIL run: the CSV trace, the gnuplot figure, the metrics as text.
//
// Trace columns (one row per recorded instant: every event and every propagation interval):
//   t        time [s]
//   i, n, theta   current, speed, position (per-unit)
//   s        switching law s = w_1 - k_i i (hybrid) or -k^T x + k_w w (continuous)
//   u, u_eq  bridge voltage and equivalent control (1.15)
//   w1       current reference the analog loop receives
//   reference  theta_c (or n_c)
//   e_n, w_n  speed limiter input and output
//   e_1      current limiter input (its output is w1)
//   x_R      integrator
//   speed_limited, current_limited, sliding   flags (0/1)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/output_paths.hpp"
#include "sil/metrics.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::sil {

// Throws std::runtime_error naming the file on failure.
void write_trace_csv(const std::filesystem::path& path, const SimulationResult& r);

// Renders the figure like the thesis' (theta, n, i and w_1, s over time, and a zoom on the
// switching after the step) with gnuplot: FILE.png / FILE.svg, or both for another name.
void write_plot(const std::filesystem::path& path, const SimulationResult& r,
                const std::string& title);

// The files write_plot(path) writes, named for a message ("--plot's data"), so that a command
// refuses another output on one of them (io::check_distinct).
[[nodiscard]] std::vector<io::NamedPath> plot_files(const std::filesystem::path& path);

[[nodiscard]] std::string metrics_text(const Metrics& m, const nlohmann::json& info,
                                       const std::string& command);

}  // namespace slimo::sil
