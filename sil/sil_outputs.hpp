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

#include <optional>

#include "design/time_optimal_bound.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/output_file.hpp"
#include "io/output_paths.hpp"
#include "sil/metrics.hpp"
#include "sil/output_units.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::sil {

// The trace's columns in `units` (per-unit: the names above), the two-mass ones last.
[[nodiscard]] std::vector<std::string> trace_columns(bool two_mass, const OutputUnits& units = {});

// A row's values in the order of trace_columns, the flags as 0 or 1, into `out` (reused from
// row to row, so that a long trace allocates once).
void trace_values(const TraceRow& r, bool two_mass, const OutputUnits& units,
                  std::vector<double>& out);

// The CSV trace, written row by row as the run makes it, so that a long run keeps no trace
// in memory; every write is checked (io::OutputError "cannot write PATH: REASON").
class TraceWriter {
 public:
  // Writes the header; the columns in `units` (per-unit: the names above).
  TraceWriter(const std::filesystem::path& path, bool two_mass, const OutputUnits& units = {});
  void row(const TraceRow& r);
  void close();  // throws io::OutputError when the last bytes cannot be written

 private:
  io::OutputFile file_;
  bool two_mass_ = false;
  OutputUnits units_;
  std::vector<double> values_;
};

// The data file the plot of `plot` reads: its rows are streamed there during the run.
[[nodiscard]] std::filesystem::path plot_data_path(const std::filesystem::path& plot);

// The time-optimal bound's profile drawn beside a run (design/time_optimal_bound.hpp), from the
// run's step time; `title` names it in the legend.
struct BoundOverlay {
  std::vector<design::BoundSample> profile;
  std::string title;
};

// Renders the figure like the thesis' (theta, n, i and w_1, m_t on the two-mass axis, s over
// the run; a zoom of a few bridge periods on the switching after the step: i and w_1, s, u;
// the torque steps marked) from plot_data_path(path), per-unit, with gnuplot: FILE.png /
// FILE.svg, or both for another name; the script beside it (plot::script_for). With a bound,
// its theta, n and i dashed over the run's (its data in bound_data_path(path)).
void write_plot(const std::filesystem::path& path, const SimulationResult& r,
                const std::string& title, const std::optional<BoundOverlay>& bound = {});
[[nodiscard]] std::filesystem::path bound_data_path(const std::filesystem::path& plot);

// The verdict and the metrics as JSON: outcome, faults, final_state (abort_reason and
// abort_t_s when aborted), and every metric (null when not reached).
[[nodiscard]] nlohmann::json result_json(const SimulationResult& r);

// The files write_plot(path) writes, named for a message ("--plot's data"), so that a command
// refuses another output on one of them (io::check_distinct).
[[nodiscard]] std::vector<io::NamedPath> plot_files(const std::filesystem::path& path);

// The outcome in words: "faulted: command timeout (fault 5) at 0.3 s; drive in FAULT at the
// end", "aborted at 0 s: REASON", "settled".
[[nodiscard]] std::string outcome_text(const SimulationResult& r);

// The result as text, its values in `units` (SI: each with its unit).
[[nodiscard]] std::string metrics_text(const SimulationResult& r, const nlohmann::json& info,
                                       const std::string& command, const OutputUnits& units = {});

}  // namespace slimo::sil
