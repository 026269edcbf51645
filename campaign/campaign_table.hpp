// The files of a campaign and the merge of its shards.
//
// FILE.csv holds one row per run, in run order:
//   run                       the run's index over the whole campaign (shards included)
//   NAME...                   the values the run took (the --vary axes, then the --draw ones)
//   outcome                   settled, not_settled, faulted, aborted, or invalid (a value the
//                             run cannot take: reason says which)
//   fault                     the first fault the drive latched, by name; empty if none
//   METRIC...                 the run's metrics as `slimo sil --json` names them (empty: not
//                             reached), in the campaign's units
//   reason                    why a run was invalid or aborted (quoted); empty otherwise
// No timing is in the table, so that the same campaign gives the same bytes on any machine,
// with any number of threads or shards. FILE.csv.campaign.json describes it: the campaign
// (equal for every shard of one campaign), the shard and its runs, and the timings.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign_plan.hpp"
#include "campaign/campaign_summary.hpp"
#include "campaign/perturbed_run.hpp"
#include "io/output_file.hpp"

namespace slimo::campaign {

// The metrics of a row, as result_json names them per-unit (SI renames some with their unit).
[[nodiscard]] const std::vector<std::string>& metric_keys();

// FILE.csv -> FILE.csv.campaign.json
[[nodiscard]] std::filesystem::path description_path(const std::filesystem::path& csv);

struct CampaignTableInfo {
  nlohmann::json identity;           // the plan, the run, the parameter set, the columns
  CampaignPlan plan;                 // as the identity says
  std::vector<std::string> metrics;  // the metric columns
  design::Shard shard;
  design::PointRange range;  // the runs of this shard: [first, last)
  nlohmann::json timing;     // wall_seconds, jobs, runs_per_core_second: not the identity
};

// The identity's plan (what --vary, --draw, --samples and --seed said).
[[nodiscard]] nlohmann::json plan_json(const CampaignPlan& plan);

// run, NAME..., outcome, fault, METRIC..., reason
[[nodiscard]] std::vector<std::string> table_columns(const CampaignTableInfo& info);

// A run's row (no newline).
[[nodiscard]] std::string format_row(std::size_t run, const std::vector<double>& values,
                                     const RunOutcome& outcome,
                                     const std::vector<std::string>& metrics);
// A row read back; throws std::runtime_error naming the file and line when malformed.
[[nodiscard]] CampaignRow parse_row(const std::string& line, const CampaignTableInfo& info,
                                    const std::filesystem::path& file, std::size_t line_number);

// Writes FILE.csv as the runs arrive (in run order), then its description. Every write
// checked (io::OutputError names the file and the reason).
class CampaignTableWriter {
 public:
  CampaignTableWriter(const std::filesystem::path& csv, const CampaignTableInfo& info);
  void add(const std::string& row);
  void finish(const CampaignTableInfo& info);

 private:
  io::OutputFile out_;
};

// The description of FILE.csv; throws std::runtime_error when absent or malformed.
[[nodiscard]] CampaignTableInfo read_description(const std::filesystem::path& csv);

// Joins shard tables into `out` and its description, in run order, each row also given to
// `summary`. Throws std::runtime_error naming the files and runs when a description is
// missing, the shards belong to different campaigns, a run is in two shards or in none, a
// table does not hold the runs its description says.
[[nodiscard]] CampaignTableInfo merge_campaign_tables(
    const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out,
    CampaignSummary& summary);

}  // namespace slimo::campaign
