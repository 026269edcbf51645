#include "parameters/firmware_parameters.hpp"

#include <limits>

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
  b.current_slew = f(plant.u_max / (plant.r_a * plant.T_a));  // (5.46): t_hg = |step| / slew
  for (std::size_t i = 0; i < 3; ++i) {
    b.observer_poles[i] = f(p.measurement.observer_poles[i]);
  }
  b.gains = gain_record(p.structure, p.gains);
  b.i_max = f(p.limits.i_max);
  b.n_max = f(p.limits.n_max);
  b.k_mn = f(p.k_mn);
  b.braking_current = p.limits.speed_limit == firmware::SpeedLimitMode::BrakingCurve
                          ? f(p.limits.braking_current)
                          : 0.0F;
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

namespace {

// What to change, for the rules whose fix the set itself says.
std::string remedy(const firmware::ValidationResult& r, const ParameterFile& p) {
  if (r.error == firmware::ParameterError::InconsistentWithGains) {
    return fmt::format(": set k_mn = {} (the speed gains' sum), or design anew",
                       p.gains.record.K_nM + p.gains.record.K_nL);
  }
  if (r.error == firmware::ParameterError::NotFinite) {
    return fmt::format(" (the firmware holds float32 numbers, at most {:.3g} in magnitude)",
                       static_cast<double>(std::numeric_limits<float>::max()));
  }
  return {};
}

}  // namespace

firmware::ParameterSet to_valid_firmware(const ParameterFile& p, const std::string& origin) {
  const firmware::ParameterSet b = to_firmware(p);
  const auto result = firmware::validate(b);
  if (!result.ok()) {
    throw ParameterFileError(fmt::format("{}: the firmware rejects the parameter set: {}{}", origin,
                                         describe(result), remedy(result, p)));
  }
  return b;
}

std::optional<std::string> dac_settings_error(int bits, double full_scale,
                                              std::string_view bits_name,
                                              std::string_view full_scale_name) {
  if (!firmware::dac_bits_valid(bits)) {
    return fmt::format("{} {} is out of range: the DAC has {} to {} bits", bits_name, bits,
                       firmware::kDacBitsMin, firmware::kDacBitsMax);
  }
  if (!firmware::dac_full_scale_valid(static_cast<float>(full_scale))) {
    return fmt::format(
        "{} {} is out of range: the DAC's full scale (w_1 at the largest code, "
        "per-unit) must be > 0 and at most {}",
        full_scale_name, full_scale, firmware::kMaxDacFullScale);
  }
  return std::nullopt;
}

void check_current_limit_fits_dac(const firmware::ParameterSet& p, double full_scale,
                                  const std::string& origin) {
  if (firmware::validate_for_dac(p, static_cast<float>(full_scale)).ok()) {
    return;
  }
  const float limit = p.gains.k_i * p.i_max;
  throw ParameterFileError(fmt::format(
      "{}: the current limit k_i i_max = {} exceeds the DAC's full scale {}, so the DAC would "
      "clip w_1 below the limit the design asked for: lower i_max to at most {} (slimo design "
      "--i-max) or raise the DAC full scale to at least {} ([run] dac_full_scale, "
      "--dac-full-scale)",
      origin, limit, full_scale, static_cast<float>(full_scale) / p.gains.k_i, limit));
}

}  // namespace slimo::parameters
