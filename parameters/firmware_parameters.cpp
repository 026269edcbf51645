#include "parameters/firmware_parameters.hpp"

#include <fmt/format.h>

namespace slimo::parameters {

namespace {

using firmware::StructureId;

StructureId structure_id(design::Structure s) {
  switch (s) {
    case design::Structure::Speed:
      return StructureId::Speed;
    case design::Structure::Position:
      return StructureId::Position;
    case design::Structure::PositionIntegrator:
      return StructureId::PositionIntegrator;
    case design::Structure::TwoMassComplete:
      return StructureId::TwoMassComplete;
    case design::Structure::TwoMassPartial:
      return StructureId::TwoMassPartial;
    case design::Structure::TwoMassLoad:
      return StructureId::TwoMassLoad;
    case design::Structure::StateFeedback:
    case design::Structure::StateFeedbackIntegrator:
      break;
  }
  throw ParameterFileError("the firmware runs motor structures only, not a state-space design");
}

float f(double v) {
  return static_cast<float>(v);
}

firmware::SpeedLimitMode limit_mode(design::SpeedLimitMode m) {
  switch (m) {
    case design::SpeedLimitMode::None:
      return firmware::SpeedLimitMode::None;
    case design::SpeedLimitMode::Fixed:
      return firmware::SpeedLimitMode::Fixed;
    case design::SpeedLimitMode::Segments:
      return firmware::SpeedLimitMode::Segments;
  }
  return firmware::SpeedLimitMode::None;
}

}  // namespace

firmware::ParameterSet to_firmware(const ParameterSet& p) {
  firmware::ParameterSet b{};  // zero: reserved bytes and unused segments
  b.structure = structure_id(p.structure);
  b.speed_source = p.measurement.speed_source;
  b.difference_samples = static_cast<std::uint8_t>(p.measurement.difference_samples);
  b.fault_action = p.supervisor.fault_action;
  b.speed_limit_mode = limit_mode(p.limits.speed_limit);
  const auto& plant = p.plant;
  b.T_E = f(p.T_E);
  b.T_theta = f(plant.T_theta);
  b.N_cap = f(plant.N_cap);
  b.k_t = plant.kind == plant_models::PlantKind::TwoMass ? f(plant.k_t) : 0.0F;
  b.T_m = f(plant.total_mechanical_time_constant());
  b.phi = f(plant.phi);
  for (std::size_t i = 0; i < 3; ++i) {
    b.observer_poles[i] = f(p.measurement.observer_poles[i]);
  }
  const auto& g = p.gains;
  b.k_i = f(g.get("k_i"));
  // The generic law feeds back the controlled position with K_theta and the motor speed with
  // K_nM: the rigid structures' K_theta, K_n and the two-mass K_thetaL, K_nM map onto them.
  b.K_theta = f(g.find("K_theta").value_or(g.find("K_thetaL").value_or(0.0)));
  b.K_nM = f(g.find("K_n").value_or(g.find("K_nM").value_or(0.0)));
  b.K_nL = f(g.find("K_nL").value_or(0.0));
  b.K_mt = f(g.find("K_mt").value_or(0.0));
  b.K_R = f(g.find("K_R").value_or(0.0));
  b.K_w = f(g.get("K_w"));
  b.i_max = f(p.limits.i_max);
  b.n_max = f(p.limits.n_max);
  b.k_mn = f(p.k_mn);
  if (p.speed_segments.size() > static_cast<std::size_t>(firmware::kMaxSegments)) {
    throw ParameterFileError(fmt::format("{} speed-limit segments: the firmware holds at most {}",
                                         p.speed_segments.size(), firmware::kMaxSegments));
  }
  b.segment_count = static_cast<std::uint8_t>(p.speed_segments.size());
  for (std::size_t j = 0; j < p.speed_segments.size(); ++j) {
    b.segments[j] = {f(p.speed_segments[j].e_start), f(p.speed_segments[j].c),
                     f(p.speed_segments[j].p)};
  }
  b.travel_min = f(p.supervisor.travel_min);
  b.travel_max = f(p.supervisor.travel_max);
  b.max_speed = f(p.supervisor.max_speed);
  b.command_timeout = f(p.supervisor.command_timeout);
  b.stop_ramp_time = f(p.supervisor.stop_ramp_time);
  firmware::seal(b);
  return b;
}

std::string describe(const firmware::ValidationResult& r) {
  if (r.field == firmware::ParameterField::Segments) {
    return fmt::format("field {}[{}]: {}", firmware::field_name(r.field), r.index,
                       firmware::error_name(r.error));
  }
  return fmt::format("field {}: {}", firmware::field_name(r.field), firmware::error_name(r.error));
}

firmware::ParameterSet to_valid_firmware(const ParameterSet& p, const std::string& origin) {
  const firmware::ParameterSet b = to_firmware(p);
  const auto result = firmware::validate(b);
  if (!result.ok()) {
    throw ParameterFileError(
        fmt::format("{}: the firmware rejects the parameter set: {}", origin, describe(result)));
  }
  return b;
}

}  // namespace slimo::parameters
