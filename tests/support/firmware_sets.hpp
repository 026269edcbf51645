// Binary parameter sets built the way a user builds them: design -> TOML set -> firmware set.
#pragma once

#include "design/design_analysis.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"
#include "tests/support/designs.hpp"

namespace slimo::testing {

struct FirmwareSetSpec {
  DesignSpec design;
  design::SpeedLimitMode speed_limit = design::SpeedLimitMode::Fixed;
  double n_max = 0.6;
  double i_max = 1.0;
  double braking_share = design::kDefaultBrakingShare;  // with SpeedLimitMode::BrakingCurve
  firmware::SpeedSource speed_source = firmware::SpeedSource::Sensor;
};

inline parameters::ParameterFile host_set(const FirmwareSetSpec& s) {
  const auto d = make_design(s.design);
  design::Limits limits;
  limits.speed_limit = s.speed_limit;
  limits.n_max = s.n_max;
  limits.i_max = s.i_max;
  limits.braking_current = s.braking_share * s.i_max;
  const auto a = design::analyse(d, limits, std::nullopt);
  auto p = parameters::from_design(d, a, limits);
  p.measurement.speed_source = s.speed_source;
  return p;
}

inline firmware::ParameterSet firmware_set(const FirmwareSetSpec& s) {
  return parameters::to_valid_firmware(host_set(s), "test");
}

// The thesis bench (5.7.12.3) and the two-mass partial design (6.12.2).
inline FirmwareSetSpec bench_spec() {
  FirmwareSetSpec s;
  s.design.poles = aligned3(160.0 / 3.0);
  return s;
}

inline FirmwareSetSpec two_mass_partial_spec() {
  FirmwareSetSpec s;
  s.design.plant = "two-mass";
  s.design.structure = design::Structure::TwoMassPartial;
  s.design.poles = aligned4(148);
  s.design.kw = "zi:-148";
  s.speed_source = firmware::SpeedSource::Difference;
  return s;
}

}  // namespace slimo::testing
