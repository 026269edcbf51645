#include "sil/cli/design_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "sil/cli/plant_options.hpp"
#include "sil/design/controller_design.hpp"
#include "sil/design/design_analysis.hpp"
#include "sil/design/design_error.hpp"
#include "sil/design/design_report.hpp"
#include "sil/design/pole_list.hpp"
#include "sil/parameters/parameter_file.hpp"

namespace slimo::cli {

namespace {

struct DesignOptions {
  PlantOptions plant;
  std::string structure;
  double te = 2.5e-3;
  std::string poles;
  std::string kw = "zi";
  std::string method = "sampled";
  std::string speed_model;
  std::string design_model = "elastic";
  double i_max = 1.0;
  double n_max = 0.6;
  std::string speed_limit;  // default: segments:6 for the thesis bench, else fixed
  double m_r_max = 1.0;
  std::optional<double> step;
  bool json = false;
  std::string params_out;
};

// The thesis' pole choice for each structure (5.4.6, 5.5.6, 5.7.10.2, 6.10.5, 6.12.2, 6.14.2 b).
std::string thesis_poles(design::Structure s) {
  switch (s) {
    case design::Structure::Speed:
      return "-160";
    case design::Structure::Position:
      return "-80+80j";
    case design::Structure::PositionIntegrator:
      return "-53.333333333333336,-53.333333333333336+53.333333333333336j";
    case design::Structure::TwoMassComplete:
      return "-148,-148+74j,-148+148j";
    case design::Structure::TwoMassPartial:
      return "-148+74j,-148+148j";
    case design::Structure::TwoMassLoad:
      return "-56,-56+56j";
    case design::Structure::StateFeedback:
    case design::Structure::StateFeedbackIntegrator:
      break;
  }
  return {};
}

design::Limits parse_limits(const DesignOptions& o, const design::DesignRequest& r) {
  design::Limits l;
  l.i_max = o.i_max;
  l.n_max = o.n_max;
  l.m_r_max = o.m_r_max;
  if (!(o.i_max > 0.0)) {
    throw design::DesignError(fmt::format("--i-max {} must be > 0", o.i_max));
  }
  if (!(o.n_max > 0.0)) {
    throw design::DesignError(fmt::format("--n-max {} must be > 0", o.n_max));
  }
  // The bench of fig. 5.34 runs six segments (5.7.15); elsewhere a fixed limit is the
  // neutral default (the segments depend on m_r,max and n_max, which the user must choose).
  const bool bench =
      r.plant.preset == "rigid" && r.structure == design::Structure::PositionIntegrator;
  const std::string mode = !o.speed_limit.empty() ? o.speed_limit : bench ? "segments:6" : "fixed";
  if (mode == "none") {
    l.speed_limit = design::SpeedLimitMode::None;
  } else if (mode == "fixed") {
    l.speed_limit = design::SpeedLimitMode::Fixed;
  } else if (mode.starts_with("segments:")) {
    l.speed_limit = design::SpeedLimitMode::Segments;
    const double n = parse_number(mode.substr(9), "--speed-limit segments:N");
    if (n != static_cast<int>(n) || n < 1) {
      throw design::DesignError("--speed-limit segments:N needs a whole number N >= 1");
    }
    l.segment_count = static_cast<int>(n);
  } else {
    throw design::DesignError(
        fmt::format("--speed-limit '{}': use none, fixed or segments:N", mode));
  }
  return l;
}

design::DesignRequest build_request(const DesignOptions& o) {
  design::DesignRequest r;
  r.plant = o.plant.build();
  const auto default_structure = [&] {
    switch (r.plant.kind) {
      case plant_models::PlantKind::Rigid:
        return "position-integrator";
      case plant_models::PlantKind::TwoMass:
        return "two-mass-partial";
      case plant_models::PlantKind::StateSpace:
        return "state-feedback";
    }
    return "";
  };
  const std::string structure = !o.structure.empty() ? o.structure : default_structure();
  const auto s = design::parse_structure(structure);
  if (!s) {
    throw design::DesignError(fmt::format(
        "unknown structure '{}' (speed, position, position-integrator, two-mass-complete, "
        "two-mass-partial, two-mass-load, state-feedback, state-feedback-integrator)",
        structure));
  }
  r.structure = *s;
  if (design::info(r.structure).plant != r.plant.kind) {
    throw design::DesignError(fmt::format("structure {} needs the {} plant, not {}", structure,
                                          kind_name(design::info(r.structure).plant),
                                          kind_name(r.plant.kind)));
  }
  const auto m = design::parse_method(o.method);
  if (!m) {
    throw design::DesignError(
        fmt::format("unknown method '{}' (sampled, continuous, pseudo-continuous)", o.method));
  }
  r.method = *m;
  r.T_E = o.te;
  const std::string poles = o.poles.empty() ? thesis_poles(r.structure) : o.poles;
  if (poles.empty()) {
    throw design::DesignError(fmt::format("--poles is required for the {} structure", structure));
  }
  r.poles = design::parse_pole_list(poles);
  r.kw = design::parse_reference_gain(o.kw);
  if (!o.speed_model.empty()) {
    r.speed_model = design::parse_speed_model(o.speed_model);
    if (!r.speed_model) {
      throw design::DesignError(
          fmt::format("unknown speed model '{}' (ideal, difference)", o.speed_model));
    }
  }
  if (o.design_model != "elastic" && o.design_model != "rigid") {
    throw design::DesignError(
        fmt::format("unknown design model '{}' (elastic, rigid)", o.design_model));
  }
  r.rigid_design_model = o.design_model == "rigid";
  return r;
}

int run(const DesignOptions& o) {
  try {
    const design::DesignRequest request = build_request(o);
    const design::Limits limits = parse_limits(o, request);
    const design::DesignResult d = design::design_controller(request);
    const design::DesignAnalysis a = design::analyse(d, limits, o.step);
    for (const auto& w : a.warnings) {
      std::cerr << "slimo design: warning: " << w << "\n";
    }
    if (!o.params_out.empty() && request.plant.kind == plant_models::PlantKind::StateSpace) {
      throw design::DesignError(
          "--params-out needs a motor plant (rigid or two-mass): the firmware runs those");
    }
    if (!o.params_out.empty()) {
      parameters::write_parameter_file(o.params_out, parameters::from_design(d, a, limits));
    }
    if (o.json) {
      std::cout << design::design_json(d, a, limits).dump(2) << "\n";
    } else {
      std::cout << design::design_text(d, a, limits);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "slimo design: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void add_design_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<DesignOptions>();
  CLI::App* cmd =
      app.add_subcommand("design",
                         "dimension the hybrid sliding-mode controller (thesis ch. 1-6); with no "
                         "flags, the thesis bench (fig. 5.34)");
  options->plant.add_to(*cmd);
  cmd->add_option("--structure", options->structure,
                  "speed, position, position-integrator, two-mass-complete, two-mass-partial, "
                  "two-mass-load, state-feedback, state-feedback-integrator (default: "
                  "position-integrator, two-mass-partial or state-feedback by plant)");
  cmd->add_option("--te", options->te, "sampling period T_E [s]")->capture_default_str();
  cmd->add_option("--poles", options->poles,
                  "continuous-time poles [rad/s], comma-separated, a+bj implies a-bj "
                  "(default: the thesis' choice for the structure)");
  cmd->add_option("--kw", options->kw, "K_w: xR, zi, zi:P, pi, pi:P or a number")
      ->capture_default_str();
  cmd->add_option("--method", options->method, "sampled, continuous, pseudo-continuous")
      ->capture_default_str();
  cmd->add_option("--speed-model", options->speed_model,
                  "speed the design models: ideal or difference (default: difference for "
                  "sampled two-mass designs, else ideal)");
  cmd->add_option("--design-model", options->design_model,
                  "two-mass-load only: elastic, or rigid (design on T_m = T_M + T_L, 6.14.2)")
      ->capture_default_str();
  cmd->add_option("--i-max", options->i_max, "current limit (per-unit)")->capture_default_str();
  cmd->add_option("--n-max", options->n_max, "speed limit (per-unit)")->capture_default_str();
  cmd->add_option("--speed-limit", options->speed_limit,
                  "none, fixed or segments:N (default: segments:6 for the thesis bench, else "
                  "fixed)");
  cmd->add_option("--mr-max", options->m_r_max,
                  "largest resistant torque the speed segments must hold (5.6.8)")
      ->capture_default_str();
  cmd->add_option("--step", options->step, "set-point step for the t_hg estimate (5.63)");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->add_option("--params-out", options->params_out, "write the parameter set (TOML)");
  cmd->callback([options, &exit_code] { exit_code = run(*options); });
}

}  // namespace slimo::cli
