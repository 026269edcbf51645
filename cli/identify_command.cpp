#include "cli/identify_command.hpp"
#include "cli/command_errors.hpp"

#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/design_options.hpp"
#include "cli/identification_run.hpp"
#include "cli/plant_options.hpp"
#include "identification/identification_plot.hpp"
#include "io/output_file.hpp"
#include "io/output_paths.hpp"

namespace slimo::cli {

namespace {

void check_paths(const IdentifyOptions& o, AxisKind kind) {
  std::vector<io::NamedPath> paths = {{"LOG", o.log},         {"--experiment", o.experiment},
                                      {"--params", o.params}, {"--candump", o.candump},
                                      {"--out", o.out},       {"--plant", o.plant.value_or("")}};
  if (!o.plot.empty()) {
    const auto plot = identification::identification_plot_files(o.plot, kind == AxisKind::TwoMass);
    paths.insert(paths.end(), plot.begin(), plot.end());
  }
  io::check_distinct(paths);
}

std::string identification_text(const nlohmann::json& j) {
  const auto& p = j["parameters"];
  const auto& h = j["confidence"];
  const bool si = j["units"] == "si";
  // A parameter by its per-unit key, or in SI by its SI key with its unit.
  const auto row = [&](const char* name, const char* si_name, const char* label, const char* unit) {
    const char* key = si ? si_name : name;
    return fmt::format("  {:<18} {:<12.6g} +- {:.3g}{}\n", label, p[key].get<double>(),
                       h[key].get<double>(), unit);
  };
  const char* torque = si ? " N m" : "";
  std::string text = fmt::format("slimo identify: {} axis from {} ({:.6g} s, {} samples)\n",
                                 j["kind"].get<std::string>(), source_text(j),
                                 j["experiment"]["duration_s"].get<double>(),
                                 j["experiment"]["samples"].get<std::size_t>());
  const auto& fit = j["fit"];
  if (j["kind"] == "two-mass") {
    const char* inertia = si ? " kg m^2" : " s";
    text += row("T_M", "J_M_kg_m2", si ? "J_M" : "T_M", inertia) +
            row("T_L", "J_L_kg_m2", si ? "J_L" : "T_L", inertia) +
            row("k_t", "K_theta_Nm_per_rad", si ? "K_theta" : "k_t", si ? " N m/rad" : "") +
            row("delta_0", "delta_0", "delta_0", "") +
            row("omega_0", "omega_0", "resonance omega_0", " rad/s") +
            row("omega_0L", "omega_0L", "  omega_0L", " rad/s") +
            row("coulomb", "coulomb_Nm", "coulomb (load)", torque) +
            row("motor_coulomb", "motor_coulomb_Nm", "coulomb (motor)", torque);
    text += fmt::format("  fit                rms {:.3g} counts over {} samples of both encoders\n",
                        fit["rms_residual"].get<double>(), fit["samples_used"].get<std::size_t>());
  } else {
    text += (si ? row("T_m", "J_kg_m2", "J", " kg m^2") : row("T_m", "", "T_m", " s")) +
            row("coulomb", "coulomb_Nm", "coulomb", torque) +
            row("coulomb_forward", "coulomb_forward_Nm", "  forward", torque) +
            row("coulomb_backward", "coulomb_backward_Nm", "  backward", torque) +
            row("resistant_torque", "resistant_torque_Nm", "resistant torque", torque) +
            row("viscous", "viscous_Nm_s_per_rad", "viscous", si ? " N m s/rad" : "");
    text += fmt::format(
        "  fit                rms {:.3g} counts over {} samples, runs {} forward, "
        "{} backward, {} left out\n",
        fit["rms_residual"].get<double>(), fit["samples_used"].get<std::size_t>(),
        fit["runs_forward"].get<int>(), fit["runs_backward"].get<int>(),
        fit["runs_left_out"].get<int>());
  }
  if (j.contains("simulated")) {
    std::string values;
    for (const auto& [name, value] : j["simulated"].items()) {
      values += fmt::format("{}{} {:.6g}", values.empty() ? "" : ", ", name, value.get<double>());
    }
    text += fmt::format("  simulated axis     {}\n", values);
  }
  for (const auto& w : j["warnings"]) {
    text += fmt::format("  warning: {}\n", w.get<std::string>());
  }
  if (!j["plant_file"].is_null()) {
    text += fmt::format("  plant file         {} (slimo design --plant {})\n",
                        j["plant_file"].get<std::string>(), j["plant_file"].get<std::string>());
  }
  return text;
}

int identify(const IdentifyOptions& o) {
  check_sources(o);
  const AxisKind kind = axis_kind(o, known_plant(o));
  check_paths(o, kind);
  Experiment e;
  Identification id;
  if (const ExitStatus failed = identify_axis("identify", o, kind, e, id); failed != kExitOk) {
    return failed;
  }
  nlohmann::json j = identification_json(o, e, id);
  if (o.units == "si") {
    j = identification_in_si(std::move(j), e.drive.plant);
  }
  j["plant_file"] = o.out.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.out);
  if (!o.out.empty()) {
    io::write_file(o.out, plant_file_text(e, id));
  }
  if (!o.plot.empty()) {
    identification::write_identification_plot(o.plot, e.record, identification_figure(e, id));
  }
  std::cout << (o.json ? j.dump(2) + "\n" : identification_text(j));
  return kExitOk;
}

}  // namespace

void add_identify_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "identify the axis' mechanics from an experiment the drive runs on it: in the SIL "
      "(--sil), on a drive's own axis (--bus B), or from a candump LOG of one; JSON, a plant "
      "file for slimo design --plant, a plot");
  cmd->footer(
      "The drive runs the experiment in its IDENTIFYING state (current steps, or a PRBS for a "
      "two-mass axis, held near the start by a centring loop; docs/identification.md) and "
      "streams its encoder counts and w_1 at every T_E; the identification sees only that. "
      "Per-unit on the plant's bases.\n"
      "Exit status: 0 identified; 2 bad input (a flag, file, log) or a failed write; 3 the "
      "experiment faulted (the axis left its window or its speed limit; a drive's link failed "
      "or it fell silent); 5 the data do not "
      "determine the plant (too little motion, too few runs in a direction), with what to "
      "change.");
  cmd->add_option("LOG", o->log, "a candump log of the experiment (a bench's; --kind required)");
  add_axis_flags(*cmd, *o, "--sil or --bus: record the bus traffic as a candump log");
  cmd->add_option("--out", o->out, "write the identified plant as a plant file (TOML)");
  cmd->add_option("--plot", o->plot,
                  "render the measured counts against the model's with gnuplot, and a two-mass "
                  "axis' frequency response (FILE.png, .svg, .pdf; no extension: both .png and "
                  ".svg)");
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->add_option("--units", o->units,
                  "the result per-unit (pu: as --set names them) or in SI on the plant's bases "
                  "(si: inertias in kg m^2, torques in N m, K_theta in N m/rad)")
      ->check(units_check())
      ->capture_default_str();
  cmd->callback(
      [o, &exit_code] { exit_code = report_errors("identify", [&] { return identify(*o); }); });
}

}  // namespace slimo::cli
