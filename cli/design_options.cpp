#include "cli/design_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "design/design_error.hpp"
#include "design/pole_list.hpp"

namespace slimo::cli {

namespace {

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

}  // namespace

design::Limits DesignOptions::limits(const design::DesignRequest& r) const {
  const DesignOptions& o = *this;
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

design::DesignRequest DesignOptions::request() const {
  const DesignOptions& o = *this;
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
  const std::string structure_name = !o.structure.empty() ? o.structure : default_structure();
  const auto s = parse_name<design::Structure>(structure_name);
  if (!s) {
    throw design::DesignError(fmt::format("unknown structure '{}' ({})", structure_name,
                                          fmt::join(names_of<design::Structure>(), ", ")));
  }
  r.structure = *s;
  if (design::info(r.structure).plant != r.plant.kind) {
    throw design::DesignError(fmt::format("structure {} needs the {} plant, not {}", structure_name,
                                          name_of(design::info(r.structure).plant),
                                          name_of(r.plant.kind)));
  }
  const auto m = design::parse_method(o.method);
  if (!m) {
    throw design::DesignError(
        fmt::format("unknown method '{}' (sampled, continuous, pseudo-continuous)", o.method));
  }
  r.method = *m;
  r.T_E = o.te;
  const std::string pole_list = o.poles.empty() ? thesis_poles(r.structure) : o.poles;
  if (pole_list.empty()) {
    throw design::DesignError(
        fmt::format("--poles is required for the {} structure", structure_name));
  }
  r.poles = design::parse_pole_list(pole_list);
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

void DesignOptions::add_to(CLI::App& cmd, const char* step_help) {
  plant.add_to(cmd);
  cmd.add_option("--structure", structure,
                 "speed, position, position-integrator, two-mass-complete, two-mass-partial, "
                 "two-mass-load, state-feedback, state-feedback-integrator (default: "
                 "position-integrator, two-mass-partial or state-feedback by plant)");
  cmd.add_option("--te", te, "sampling period T_E [s]")->capture_default_str();
  cmd.add_option("--poles", poles,
                 "continuous-time poles [rad/s], comma-separated, a+bj implies a-bj "
                 "(default: the thesis' choice for the structure)");
  cmd.add_option("--kw", kw, "K_w: xR, zi, zi:P, pi, pi:P or a number")->capture_default_str();
  cmd.add_option("--method", method, "sampled, continuous, pseudo-continuous")
      ->capture_default_str();
  cmd.add_option("--speed-model", speed_model,
                 "speed the design models: ideal or difference (default: difference for "
                 "sampled two-mass designs, else ideal)");
  cmd.add_option("--design-model", design_model,
                 "two-mass-load only: elastic, or rigid (design on T_m = T_M + T_L, 6.14.2)")
      ->capture_default_str();
  cmd.add_option("--i-max", i_max, "current limit (per-unit)")->capture_default_str();
  cmd.add_option("--n-max", n_max, "speed limit (per-unit)")->capture_default_str();
  cmd.add_option("--speed-limit", speed_limit,
                 "none, fixed or segments:N (default: segments:6 for the thesis bench, else "
                 "fixed)");
  cmd.add_option("--mr-max", m_r_max,
                 "largest resistant torque the speed segments must hold (5.6.8)")
      ->capture_default_str();
  cmd.add_option("--step", step, step_help);
}

}  // namespace slimo::cli
