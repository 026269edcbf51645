#include "cli/sweep_command.hpp"
#include "cli/command_errors.hpp"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/design_options.hpp"
#include "cli/progress_line.hpp"
#include "cli/sweep_options.hpp"
#include "design/design_error.hpp"
#include "design/design_units.hpp"
#include "design/root_locus_plot.hpp"
#include "design/sensitivity_sweep.hpp"
#include "design/sweep_table.hpp"
#include "io/output_paths.hpp"

namespace slimo::cli {

namespace {

struct SweepCommandOptions {
  DesignOptions design;
  std::string vary, scale_gain, shard, out, plot, units = "pu";
  std::vector<std::string> merge;
  unsigned jobs = 0;
  bool json = false;
};

// The flags that define a sweep; the shards of a merge carry them already.
constexpr const char* kSweepFlags[] = {"--plant",        "--set",  "--structure",  "--te",
                                       "--poles",        "--kw",   "--method",     "--speed-model",
                                       "--design-model", "--vary", "--scale-gain", "--shard",
                                       "--jobs"};

nlohmann::json coordinates_json(const design::SweepGrid& grid, std::size_t point) {
  const design::GridCoordinates c = grid.at(point);
  nlohmann::json j = {{"point", point}};
  if (c.parameter) {
    j[grid.parameter->name] = *c.parameter;
  }
  if (c.scale) {
    j["scale"] = *c.scale;
  }
  return j;
}

std::string coordinates_text(const design::SweepGrid& grid, std::size_t point) {
  const design::GridCoordinates c = grid.at(point);
  std::string s;
  if (c.parameter) {
    s = fmt::format("{} = {:.6g}", grid.parameter->name, *c.parameter);
  }
  if (c.scale) {
    s += fmt::format("{}{} x {:.6g}", s.empty() ? "" : ", ", grid.gain->name, *c.scale);
  }
  return s;
}

// The runs a summary lists: the first and the last few, with `gap` called between them when
// runs were left out (a 2-D sweep can have one per grid row, thousands of them).
template <typename Run, typename Gap = void (*)()>
void for_each_listed_run(
    const design::UnstableRuns& runs, Run&& run, Gap&& gap = [] {}) {
  for (const auto& r : runs.first()) {
    run(r);
  }
  if (runs.omitted() > 0) {
    gap();
  }
  for (const auto& r : runs.last()) {
    run(r);
  }
}

// The sweep's gains in `units`: in SI on the bases of the plant its description names (the
// description carries the nominal values, so a merge converts as the sweep would).
nlohmann::json gains_in(const design::SweepTableInfo& info, std::string_view units) {
  if (units != "si") {
    return info.gains;
  }
  const nlohmann::json& plant = info.identity["plant"];
  plant_models::PlantParameters p;
  p.kind = parse_name<plant_models::PlantKind>(plant["kind"].get<std::string>())
               .value_or(plant_models::PlantKind::StateSpace);
  if (p.kind != plant_models::PlantKind::StateSpace) {
    const nlohmann::json& values = plant["parameters"];
    p.nominal = {values["U_n"].get<double>(), values["I_n"].get<double>(),
                 values["Omega_n"].get<double>(), values["Theta_n"].get<double>()};
  }
  try {
    return design::gains_in_si(info.gains, p, info.identity["structure"] == "speed");
  } catch (const std::invalid_argument& e) {
    throw design::DesignError(fmt::format("--units si: {}", e.what()));
  }
}

nlohmann::json summary_json(const design::SweepTableInfo& info, const design::SweepSummary& s,
                            const std::string& out, std::string_view units) {
  nlohmann::json runs = nlohmann::json::array();
  for_each_listed_run(s.unstable_runs, [&](const design::UnstableRun& r) {
    runs.push_back({{"first", coordinates_json(info.grid, r.first)},
                    {"last", coordinates_json(info.grid, r.last)}});
  });
  return {{"out", out},
          {"points", info.grid.size()},
          {"shard", {{"index", info.shard.index}, {"count", info.shard.count}}},
          {"first_point", info.range.first},
          {"end_point", info.range.last},
          {"evaluated_points", s.points},
          {"poles_per_point", info.poles_per_point},
          {"stable_points", s.stable},
          {"unstable_points", s.points - s.stable},
          {"stable", s.stable == s.points},
          {"max_re", s.points > 0 ? nlohmann::json(s.max_re) : nlohmann::json(nullptr)},
          {"first_unstable", s.unstable_runs.count() == 0
                                 ? nlohmann::json(nullptr)
                                 : coordinates_json(info.grid, s.unstable_runs.first()[0].first)},
          {"unstable_runs", runs},
          {"unstable_run_count", s.unstable_runs.count()},
          {"unstable_runs_omitted", s.unstable_runs.omitted()},
          {"gains", gains_in(info, units)},
          {"units", units}};
}

std::string summary_text(const design::SweepTableInfo& info, const design::SweepSummary& s,
                         const std::string& out) {
  const std::string points =
      info.range.size() == 0
          ? std::string("no points")
          : fmt::format("points {} to {}", info.range.first, info.range.last - 1);
  std::string text = fmt::format(
      "slimo sweep: {} on {}, T_E = {:.4g} ms: {} grid points, shard {}/{} ({}) -> {}\n"
      "  {} poles per point; {} stable and {} unstable points; largest real part {:.6g} rad/s\n",
      info.identity["structure"].get<std::string>(),
      info.identity["plant"]["preset"].get<std::string>(), info.identity["te"].get<double>() * 1e3,
      info.grid.size(), info.shard.index, info.shard.count, points, out, info.poles_per_point,
      s.stable, s.points - s.stable, s.max_re);
  for_each_listed_run(
      s.unstable_runs,
      [&](const design::UnstableRun& r) {
        text += fmt::format("  unstable from {} to {} (points {} to {})\n",
                            coordinates_text(info.grid, r.first),
                            coordinates_text(info.grid, r.last), r.first, r.last);
      },
      [&] {
        text += fmt::format("  ... {} more unstable runs (of {}; --json lists the same ones)\n",
                            s.unstable_runs.omitted(), s.unstable_runs.count());
      });
  return text;
}

std::string plot_title(const design::SweepTableInfo& info) {
  const design::SweepGrid& g = info.grid;
  std::string what;
  if (g.parameter) {
    what = fmt::format("{} = {:g} ... {:g}", g.parameter->name, g.parameter->lo, g.parameter->hi);
  }
  if (g.gain) {
    what += fmt::format("{}{} x ({:g} ... {:g})", what.empty() ? "" : ", ", g.gain->name,
                        g.gain->lo, g.gain->hi);
  }
  return fmt::format("Root locus, {} on {}, T_E = {:.4g} ms: {}",
                     info.identity["structure"].get<std::string>(),
                     info.identity["plant"]["preset"].get<std::string>(),
                     info.identity["te"].get<double>() * 1e3, what);
}

void report(const SweepCommandOptions& o, const design::SweepTableInfo& info,
            const design::SweepSummary& summary) {
  if (!o.plot.empty()) {
    design::write_root_locus_plot(o.plot, o.out, info.grid, plot_title(info));
  }
  std::cout << (o.json ? summary_json(info, summary, o.out, o.units).dump(2) + "\n"
                       : summary_text(info, summary, o.out));
}

void run_merge(const SweepCommandOptions& o, const CLI::App& cmd) {
  for (const char* flag : kSweepFlags) {
    if (cmd.count(flag) > 0) {
      throw design::DesignError(fmt::format(
          "--merge joins shard tables, which carry their sweep: {} does not apply", flag));
    }
  }
  std::vector<std::filesystem::path> shards(o.merge.begin(), o.merge.end());
  const design::SweepSummary summary = design::merge_sweep_tables(shards, o.out);
  report(o, design::read_description(o.out), summary);
}

void run_sweep(const SweepCommandOptions& o) {
  const design::DesignRequest request = design_request(o.design.with_defaults());
  const design::DesignResult d = design::design_controller(request);
  design::SweepGrid grid{parse_grid_axis(o.vary, "--vary"),
                         parse_grid_axis(o.scale_gain, "--scale-gain")};
  const design::SensitivitySweep sweep = design::make_sensitivity_sweep(d, grid);
  design::SweepTableInfo info;
  info.identity = design::sweep_identity(d, sweep.grid);
  for (const auto& [name, value] : d.gains.named()) {
    info.gains[name] = value;
  }
  info.grid = sweep.grid;
  info.poles_per_point = design::sweep_poles(sweep, 0).size();
  info.shard = parse_shard(o.shard);
  info.range = design::shard_range(sweep.grid.size(), info.shard);
  design::SweepTableWriter writer(o.out, info.grid);
  design::SweepSummary summary;
  ProgressLine progress("sweep", "points");
  design::run_sweep(
      sweep, info.range, o.jobs,
      [&](std::size_t point, const design::Roots& poles) {
        writer.add(point, poles);
        summary.add(point, poles);
      },
      std::ref(progress));
  writer.finish(info);
  report(o, info, summary);
}

// Refuses two files of the sweep on one path: the shards it merges and every output.
void check_paths(const SweepCommandOptions& o) {
  std::vector<io::NamedPath> paths = {{"--out", o.out},
                                      {"--out's description", design::description_path(o.out)}};
  for (const auto& shard : o.merge) {
    paths.push_back({"--merge", shard});
  }
  if (!o.plot.empty()) {
    const auto plot = design::root_locus_files(o.plot);
    paths.insert(paths.end(), plot.begin(), plot.end());
  }
  io::check_distinct(paths);
}

int run(const SweepCommandOptions& o, const CLI::App& cmd) {
  return report_errors("sweep", [&] {
    if (o.out.empty()) {
      throw design::DesignError("--out FILE.csv is required");
    }
    check_paths(o);
    if (o.merge.empty()) {
      run_sweep(o);
    } else {
      run_merge(o, cmd);
    }
    return 0;
  });
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "closed-loop pole loci while one plant parameter or one gain's scale runs over a grid, the "
      "design held fixed (thesis 6.11, 6.13)");
  options->design.add_to(*cmd, "set-point step (not used by the sweep)");
  cmd->add_option("--vary", options->vary,
                  "NAME=LO:HI:STEP: a plant parameter (as for --set); T_M or T_L of the two-mass "
                  "plant moves with T_M + T_L held (6.11)");
  cmd->add_option("--scale-gain", options->scale_gain,
                  "K_NAME=LO:HI:STEP: a factor on one gain of the design (k_i scales the others "
                  "by its inverse, fig. 6.18); with --vary the grid is the product");
  cmd->add_option("--shard", options->shard,
                  "I/N: evaluate only shard I of N (contiguous blocks of points)");
  cmd->add_option("--jobs", options->jobs, "threads (default 0: every core)");
  cmd->add_option("--out", options->out,
                  "the table FILE.csv (point,value[,scale],re,im) and FILE.csv.sweep.json");
  cmd->add_option("--plot", options->plot,
                  "root locus with gnuplot: FILE.png / FILE.svg, or both for another name");
  cmd->add_option("--merge", options->merge,
                  "join these shard tables into --out (no sweep flags: the shards carry them)")
      ->check(shard_tables_check());
  cmd->add_flag("--json", options->json, "print the summary as one JSON object");
  cmd->add_option("--units", options->units,
                  "pu (per-unit, the default) or si: the summary's gains in SI on the plant's "
                  "bases (the poles are in rad/s either way)")
      ->check(units_check());
  cmd->callback([options, cmd, &exit_code] { exit_code = run(*options, *cmd); });
}

}  // namespace slimo::cli
