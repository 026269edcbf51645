#include "cli/campaign_command.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "campaign/campaign_plan.hpp"
#include "campaign/campaign_plot.hpp"
#include "campaign/campaign_runner.hpp"
#include "campaign/campaign_summary.hpp"
#include "campaign/campaign_table.hpp"
#include "campaign/perturbed_run.hpp"
#include "cli/command_errors.hpp"
#include "cli/numbers.hpp"
#include "cli/progress_line.hpp"
#include "cli/sil_command.hpp"
#include "cli/simulation_options.hpp"
#include "cli/sweep_options.hpp"
#include "io/output_paths.hpp"
#include "sil/output_units.hpp"

namespace slimo::cli {

namespace {

struct CampaignOptions {
  SimulationOptions run;
  std::vector<std::string> vary, draw, merge;
  std::size_t samples = 1;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
  std::string shard, out, plot, plot_metric;
};

// What a merge takes besides its shards: the rest is in the shards.
const std::set<std::string> kMergeFlags = {"--merge",       "--out",  "--plot",
                                           "--plot-metric", "--json", "--require-settled"};

campaign::CampaignPlan plan_of(const CampaignOptions& o) {
  campaign::CampaignPlan plan;
  for (const auto& v : o.vary) {
    plan.grid.push_back(*parse_grid_axis(v, "--vary"));
  }
  for (const auto& d : o.draw) {
    plan.draws.push_back(campaign::parse_draw(d));
  }
  plan.samples = o.samples;
  plan.seed = o.seed;
  campaign::check_plan(plan);
  return plan;
}

campaign::CampaignBase base_of(const PreparedRun& p) {
  campaign::CampaignBase base;
  base.setup = p.setup;
  base.limits = p.set.limits;
  base.speed_control = design::info(p.set.structure).speed_control;
  base.k_i = p.set.gains.record.k_i;
  base.units = p.units;
  if (!p.duration_given) {
    base.duration_for_step = [set = p.set](double step) { return default_duration(set, step); };
  }
  return base;
}

// The metric columns in the campaign's units (SI names some with their unit).
std::vector<std::string> metric_columns(const campaign::CampaignBase& base) {
  const sil::OutputUnits units =
      sil::output_units(base.units, base.setup.plant, base.k_i, base.speed_control);
  std::vector<std::string> columns;
  for (const auto& key : campaign::metric_keys()) {
    nlohmann::json j = {{key, 0.0}};
    sil::convert_result(j, units);
    j.erase("units");
    columns.push_back(j.begin().key());
  }
  return columns;
}

nlohmann::json friction_json(const plant_models::Friction& f) {
  return {{"viscous", f.viscous}, {"coulomb", f.coulomb}, {"stiction", f.stiction}};
}

nlohmann::json timed_json(const std::vector<sil::TimedValue>& steps) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& s : steps) {
    j.push_back({s.t, s.value});
  }
  return j;
}

// What makes two shards parts of one campaign: the plan, the nominal run, the parameter set.
nlohmann::json identity_of(const campaign::CampaignPlan& plan, const PreparedRun& p,
                           const std::vector<std::string>& metrics) {
  const sil::HybridSetup& s = p.setup;
  nlohmann::json plant = nlohmann::json::object();
  for (const auto* d : plant_models::parameters_of(s.plant.kind)) {
    plant[std::string(d->name)] = plant_models::get_parameter(s.plant, *d);
  }
  return {{"plan", campaign::plan_json(plan)},
          {"metrics", metrics},
          {"units", p.units},
          {"run",
           {{"mode", p.mode},
            {"structure", design::info(p.set.structure).name},
            {"speed_control", design::info(p.set.structure).speed_control},
            {"plant", {{"kind", name_of(s.plant.kind)}, {"parameters", plant}}},
            {"duration", p.duration_given ? nlohmann::json(s.duration)
                                          : nlohmann::json("the default for each step")},
            {"setpoints", timed_json(s.setpoints)},
            {"load_torque", timed_json(s.resistant_torque)},
            {"friction", friction_json(s.friction)},
            {"motor_friction", friction_json(s.motor_friction)},
            {"dac", {{"bits", s.dac.bits}, {"full_scale", s.dac.full_scale}}},
            {"delay", s.delay},
            {"in_position_band", s.recording.in_position_band}}},
          {"parameter_set", parameters::to_toml(p.set)}};
}

// The summary of the table's rows: worst by the in-position time (the settling time for a
// speed structure), the figure's metric as asked.
campaign::CampaignSummary summary_for(const campaign::CampaignTableInfo& info,
                                      const std::string& figure_metric) {
  const auto index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::ranges::find(info.metrics, name) - info.metrics.begin());
  };
  const bool speed = info.identity.at("run").at("speed_control").get<bool>();
  const std::size_t ranking = index(speed ? "settling_time_s" : "in_position_time_s");
  std::size_t figure = ranking;
  if (!figure_metric.empty()) {
    figure = index(figure_metric);
    if (figure == info.metrics.size()) {
      throw std::runtime_error(
          fmt::format("--plot-metric {}: not a metric of the table; its are {}", figure_metric,
                      fmt::join(info.metrics, ", ")));
    }
  }
  return {info.plan.names(), info.metrics, ranking, figure, info.plan.runs()};
}

std::string title_of(const campaign::CampaignTableInfo& info) {
  std::string varied;
  for (const auto& n : info.plan.names()) {
    varied += (varied.empty() ? "" : ", ") + n;
  }
  const auto& run = info.identity.at("run");
  return fmt::format("slimo campaign: {} runs, {} {} on the {} plant ({}), {} varied",
                     info.plan.runs(), run.at("structure").get<std::string>(),
                     run.at("mode").get<std::string>(),
                     run.at("plant").at("kind").get<std::string>(),
                     info.identity.at("units").get<std::string>(), varied);
}

int report(const CampaignOptions& o, const campaign::CampaignTableInfo& info,
           const campaign::CampaignSummary& summary) {
  if (!o.plot.empty()) {
    campaign::write_campaign_plot(o.plot, info.plan, summary.figure_values(),
                                  summary.figure_metric(), title_of(info));
  }
  if (o.run.json) {
    nlohmann::json j = summary.to_json();
    j["out"] = o.out;
    j["campaign_runs"] = info.plan.runs();
    j["shard"] = {{"index", info.shard.index}, {"count", info.shard.count}};
    j["first_run"] = info.range.first;
    j["end_run"] = info.range.last;
    j["units"] = info.identity.at("units");
    j["timing"] = info.timing;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{}: shard {}/{} (runs {} to {}) -> {}\n", title_of(info),
                             info.shard.index, info.shard.count, info.range.first,
                             static_cast<long long>(info.range.last) - 1, o.out)
              << summary.to_text();
  }
  const std::size_t unsettled = summary.runs() - summary.count("settled");
  if (o.run.require_settled && unsettled > 0) {
    report_failure(
        "campaign", kExitNotSettled,
        fmt::format("{} of {} runs did not settle (--require-settled)", unsettled, summary.runs()));
    return kExitNotSettled;
  }
  return kExitOk;
}

int run_merge(const CampaignOptions& o, const CLI::App& cmd) {
  for (const CLI::Option* option : cmd.get_options()) {
    if (option->count() > 0 && !kMergeFlags.contains(option->get_name())) {
      throw std::runtime_error(
          fmt::format("--merge joins shard tables, which carry their campaign: {} does not apply",
                      option->get_name()));
    }
  }
  const std::vector<std::filesystem::path> shards(o.merge.begin(), o.merge.end());
  campaign::CampaignSummary summary =
      summary_for(campaign::read_description(shards.front()), o.plot_metric);
  const campaign::CampaignTableInfo info = campaign::merge_campaign_tables(shards, o.out, summary);
  return report(o, info, summary);
}

int run_campaign(const CampaignOptions& o) {
  const PreparedRun prepared = prepare_run("campaign", o.run);
  const campaign::CampaignBase base = base_of(prepared);
  campaign::CampaignTableInfo info;
  info.plan = plan_of(o);
  campaign::check_names(base, info.plan.names());
  info.metrics = metric_columns(base);
  info.identity = identity_of(info.plan, prepared, info.metrics);
  info.shard = parse_shard(o.shard);
  info.range = design::shard_range(info.plan.runs(), info.shard);
  campaign::CampaignSummary summary = summary_for(info, o.plot_metric);
  campaign::CampaignTableWriter writer(o.out, info);
  ProgressLine progress("campaign", "runs");
  const auto start = std::chrono::steady_clock::now();
  campaign::run_campaign(
      base, info.plan, info.metrics, info.range, o.jobs,
      [&](std::size_t run, const std::string& row) {
        writer.add(row);
        summary.add(campaign::parse_row(row, info, o.out, run - info.range.first + 2));
      },
      std::ref(progress));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const unsigned threads = campaign::thread_count(o.jobs);
  const double runs = static_cast<double>(info.range.size());
  info.timing = {
      {"wall_seconds", wall},
      {"threads", threads},
      {"runs_per_second", wall > 0.0 ? runs / wall : 0.0},
      {"runs_per_core_second",
       wall > 0.0 ? runs / (wall * std::min<double>(threads, std::max(runs, 1.0))) : 0.0}};
  writer.finish(info);
  return report(o, info, summary);
}

// Refuses two files of the campaign on one path.
void check_paths(const CampaignOptions& o) {
  std::vector<io::NamedPath> paths = {{"--out", o.out},
                                      {"--out's description", campaign::description_path(o.out)},
                                      {"--scenario", o.run.scenario},
                                      {"--params", o.run.params}};
  for (const auto& shard : o.merge) {
    paths.push_back({"--merge", shard});
    paths.push_back({"--merge's description", campaign::description_path(shard)});
  }
  if (!o.plot.empty()) {
    const auto plot = campaign::campaign_plot_files(o.plot);
    paths.insert(paths.end(), plot.begin(), plot.end());
  }
  std::erase_if(paths, [](const io::NamedPath& p) { return p.path.empty(); });
  io::check_distinct(paths);
}

int run(const CampaignOptions& o, const CLI::App& cmd) {
  return report_errors("campaign", [&] {
    if (o.out.empty()) {
      throw std::runtime_error("--out FILE.csv is required (the table, one row per run)");
    }
    check_paths(o);
    return o.merge.empty() ? run_campaign(o) : run_merge(o, cmd);
  });
}

}  // namespace

void add_campaign_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "one controller (designed on the nominal plant, or --params), many SIL runs on perturbed "
      "plants: grids (--vary) and Monte Carlo draws (--draw), every core, shards for a cluster");
  o->run.add_to(*cmd, false);
  std::vector<std::string_view> run_names;
  for (const auto& p : campaign::run_parameters()) {
    run_names.push_back(p.name);
  }
  cmd->add_option("--vary", o->vary,
                  fmt::format("NAME=LO:HI:STEP: a grid axis (repeatable: the product, the last "
                              "fastest); NAME is a plant parameter (as --set) or one of the "
                              "run's: {} (per-unit, delays in s, rates in Hz)",
                              fmt::join(run_names, ", ")));
  cmd->add_option("--draw", o->draw,
                  "NAME=normal:MEAN:SD, NAME=uniform:LO:HI or NAME=lognormal:MEDIAN:SIGMA: a "
                  "parameter drawn at random for each of --samples runs (repeatable)");
  cmd->add_option("--samples", o->samples, "draws at each grid point (with --draw)")
      ->check(CLI::Range(std::size_t{1}, campaign::kMaxRuns))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed,
                  "the draws' seed: the same seed gives the same table, byte for byte, with "
                  "any --jobs or --shard")
      ->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "threads (default 0: every core; at most 256)")
      ->check(CLI::Range(0U, 256U));
  cmd->add_option("--shard", o->shard,
                  "I/N: run only shard I of N (contiguous blocks of runs), for a cluster's job "
                  "array; --merge joins the shards");
  cmd->add_option("--merge", o->merge,
                  "join these shard tables into --out (no campaign flags: the shards carry them)")
      ->check(shard_tables_check());
  cmd->add_option("--out", o->out,
                  "the table FILE.csv (one row per run) and FILE.csv.campaign.json");
  cmd->add_option("--plot", o->plot,
                  "the figure with gnuplot (FILE.png / FILE.svg): a heat map over the first "
                  "two --vary axes, else the metric's histogram and distribution");
  cmd->add_option("--plot-metric", o->plot_metric,
                  "the figure's metric, a column of the table (default in_position_time_s)");
  cmd->footer(
      "Each run's verdict is in the table (outcome: settled, not_settled, faulted, aborted, or "
      "invalid for a value the run cannot take). Exit status: 0 when the campaign ran, 4 with "
      "--require-settled when a run did not settle, 2 bad input or a failed write.");
  cmd->callback([o, cmd, &exit_code] { exit_code = run(*o, *cmd); });
}

}  // namespace slimo::cli
