#include "parameters/firmware_parameters.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace slimo::parameters {

namespace {

float f(double v) {
  return static_cast<float>(v);
}

firmware::StructureId structure_id(design::Structure s) {
  if (!firmware::runs_on_firmware(s)) {
    throw ParameterFileError("the firmware runs motor structures only, not a state-space design");
  }
  return s;
}

// The design's record in float. A gain the structure does not feed back must be 0 there
// (6.95, 6.103): a value in it is an error naming the structure's gains, never dropped.
firmware::GainRecord<float> gain_record(design::Structure s, const design::Gains& g) {
  firmware::GainRecord<float> out{};
  for (std::size_t i = 0; i < firmware::kGainCount; ++i) {
    const auto gain = static_cast<firmware::Gain>(i);
    if (firmware::find_gain(s, gain) == nullptr && g.record[gain] != 0.0) {
      throw ParameterFileError(fmt::format("{} = {} is not a gain of the {} structure (gains: {})",
                                           name_of(gain), g.record[gain], name_of(s),
                                           fmt::join(design::gain_names(s), ", ")));
    }
    out[gain] = f(g.record[gain]);
  }
  return out;
}

}  // namespace

firmware::ParameterSet to_firmware(const ParameterFile& p) {
  firmware::ParameterSet b{};  // zero: reserved bytes and unused segments
  b.structure = structure_id(p.structure);
  b.speed_source = p.measurement.speed_source;
  b.difference_samples = static_cast<std::uint8_t>(p.measurement.difference_samples);
  b.fault_action = p.supervisor.fault_action;
  b.speed_limit_mode = p.limits.speed_limit;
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
  b.gains = gain_record(p.structure, p.gains);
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
    return fmt::format("field {}[{}]: {}", name_of(r.field), r.index, name_of(r.error));
  }
  return fmt::format("field {}: {}", name_of(r.field), name_of(r.error));
}

firmware::ParameterSet to_valid_firmware(const ParameterFile& p, const std::string& origin) {
  const firmware::ParameterSet b = to_firmware(p);
  const auto result = firmware::validate(b);
  if (!result.ok()) {
    throw ParameterFileError(
        fmt::format("{}: the firmware rejects the parameter set: {}", origin, describe(result)));
  }
  return b;
}

}  // namespace slimo::parameters
