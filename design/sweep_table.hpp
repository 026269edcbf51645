// The files of a sensitivity sweep (thesis 6.11, 6.13) and the merge of its shards.
//
// FILE.csv is a plain table, one row per grid point and pole, in point order:
//   point   index of the grid point (0-based, over the whole grid, shards included)
//   value   the varied parameter's value (--vary), or the gain's factor (--scale-gain alone)
//   scale   the gain's factor, only when both --vary and --scale-gain are given
//   re, im  the closed-loop pole s = ln z / T_E [rad/s] (-inf for z = 0)
// FILE.csv.sweep.json describes it: the sweep (design inputs and grid: equal for every shard of
// one sweep), the number of points and of poles per point, the shard and its points, the gains.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "design/controller_design.hpp"
#include "design/sensitivity_sweep.hpp"
#include "io/output_file.hpp"

namespace slimo::design {

// The fields joined by commas (a table's header).
[[nodiscard]] std::string join_fields(const std::vector<std::string>& fields);
// The first key of `a` whose value `b` does not share, `otherwise` when they agree: what
// differs between the descriptions of two shards.
[[nodiscard]] std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                                           std::string_view otherwise);

// FILE.csv -> FILE.csv.sweep.json
[[nodiscard]] std::filesystem::path description_path(const std::filesystem::path& csv);

// What makes two shards parts of one sweep: the design's inputs and the grid.
[[nodiscard]] nlohmann::json sweep_identity(const DesignResult& design, const SweepGrid& grid);

struct SweepTableInfo {
  nlohmann::json identity;
  nlohmann::json gains;  // the fixed design's gains (information)
  SweepGrid grid;
  std::size_t poles_per_point = 0;
  Shard shard;
  PointRange range;
};

// Column names for a grid: point,value[,scale],re,im.
[[nodiscard]] std::vector<std::string> sweep_columns(const SweepGrid& grid);

// Writes FILE.csv as the points arrive (in point order), then its description.
class SweepTableWriter {
 public:
  // Every write checked: throws io::OutputError naming the file and the reason.
  SweepTableWriter(const std::filesystem::path& csv, const SweepGrid& grid);
  void add(std::size_t point, const Roots& poles);
  void finish(const SweepTableInfo& info);

 private:
  SweepGrid grid_;
  io::OutputFile out_;
};

// Joins shard tables into `out` (and its description), in point order. Throws DesignError
// naming the files and points when a description is missing, the shards belong to different
// sweeps, a point is in two shards or in none. Returns the summary of the whole sweep.
SweepSummary merge_sweep_tables(const std::vector<std::filesystem::path>& shards,
                                const std::filesystem::path& out);

// The description of FILE.csv (throws DesignError when absent or malformed).
[[nodiscard]] SweepTableInfo read_description(const std::filesystem::path& csv);

}  // namespace slimo::design
