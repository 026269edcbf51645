#include "firmware/parameter_validation.hpp"

#include <cmath>

namespace slimo::firmware {

namespace {

constexpr float kMaxSamplingPeriod = 0.1F;     // s
constexpr float kContinuityTolerance = 1e-4F;  // relative, between adjacent segments

struct Check {
  ValidationResult result;
  // Records the first failure only.
  bool fail(ParameterError e, ParameterField f, std::uint8_t index = 0) {
    if (result.ok()) {
      result = {e, f, index};
    }
    return false;
  }
  bool finite(float v, ParameterField f) {
    return std::isfinite(v) ? true : fail(ParameterError::NotFinite, f);
  }
  bool positive(float v, ParameterField f) {
    if (!finite(v, f)) {
      return false;
    }
    return v > 0.0F ? true : fail(ParameterError::OutOfRange, f);
  }
  bool non_negative(float v, ParameterField f) {
    if (!finite(v, f)) {
      return false;
    }
    return v >= 0.0F ? true : fail(ParameterError::OutOfRange, f);
  }
  bool zero_for_structure(float v, ParameterField f) {
    if (!finite(v, f)) {
      return false;
    }
    return v == 0.0F ? true : fail(ParameterError::InconsistentWithStructure, f);
  }
};

void check_header(const ParameterSet& p, Check& c) {
  if (p.magic != kParameterMagic) {
    c.fail(ParameterError::BadMagic, ParameterField::Magic);
  } else if (p.version != kParameterVersion) {
    c.fail(ParameterError::UnsupportedVersion, ParameterField::Version);
  } else if (p.size != sizeof(ParameterSet)) {
    c.fail(ParameterError::WrongSize, ParameterField::Size);
  } else if (p.crc != compute_crc(p)) {
    c.fail(ParameterError::BadCrc, ParameterField::Crc);
  }
}

void check_enumerations(const ParameterSet& p, Check& c) {
  if (static_cast<std::uint8_t>(p.structure) >
      static_cast<std::uint8_t>(StructureId::TwoMassLoad)) {
    c.fail(ParameterError::OutOfRange, ParameterField::Structure);
  }
  if (static_cast<std::uint8_t>(p.speed_source) > static_cast<std::uint8_t>(SpeedSource::Sensor)) {
    c.fail(ParameterError::OutOfRange, ParameterField::SpeedSource);
  }
  if (p.difference_samples < 1 || p.difference_samples > kMaxDifferenceSamples) {
    c.fail(ParameterError::OutOfRange, ParameterField::DifferenceSamples);
  }
  if (static_cast<std::uint8_t>(p.fault_action) >
      static_cast<std::uint8_t>(FaultAction::ControlledStop)) {
    c.fail(ParameterError::OutOfRange, ParameterField::FaultAction);
  }
  if (static_cast<std::uint8_t>(p.speed_limit_mode) >
      static_cast<std::uint8_t>(SpeedLimitMode::Segments)) {
    c.fail(ParameterError::OutOfRange, ParameterField::SpeedLimitMode);
  }
  if (p.reserved[0] != 0 || p.reserved[1] != 0) {
    c.fail(ParameterError::OutOfRange, ParameterField::Reserved);
  }
}

void check_plant(const ParameterSet& p, Check& c) {
  if (c.positive(p.T_E, ParameterField::T_E) && p.T_E > kMaxSamplingPeriod) {
    c.fail(ParameterError::OutOfRange, ParameterField::T_E);
  }
  c.positive(p.T_theta, ParameterField::T_theta);
  if (c.positive(p.N_cap, ParameterField::N_cap) && p.N_cap < 1.0F) {
    c.fail(ParameterError::OutOfRange, ParameterField::N_cap);
  }
  if (is_two_mass(p.structure)) {
    c.positive(p.k_t, ParameterField::k_t);
  } else {
    c.non_negative(p.k_t, ParameterField::k_t);
  }
  if (p.speed_source == SpeedSource::Observer) {
    c.positive(p.T_m, ParameterField::T_m);
    c.positive(p.phi, ParameterField::phi);
    for (const float pole : p.observer_poles) {
      if (c.finite(pole, ParameterField::ObserverPoles) && !(pole < 0.0F)) {
        c.fail(ParameterError::OutOfRange, ParameterField::ObserverPoles);
      }
    }
  }
}

// Which gains a structure may feed back (6.95, 6.103, 6.104; 5.53, 5.106).
void check_gains(const ParameterSet& p, Check& c) {
  const StructureId s = p.structure;
  c.positive(p.k_i, ParameterField::k_i);
  c.finite(p.K_w, ParameterField::K_w);
  c.finite(p.K_nM, ParameterField::K_nM);
  if (is_speed_control(s)) {
    c.zero_for_structure(p.K_theta, ParameterField::K_theta);
  } else {
    c.finite(p.K_theta, ParameterField::K_theta);
  }
  if (s == StructureId::TwoMassComplete || s == StructureId::TwoMassPartial ||
      s == StructureId::TwoMassLoad) {
    c.finite(p.K_nL, ParameterField::K_nL);
  } else {
    c.zero_for_structure(p.K_nL, ParameterField::K_nL);
  }
  if (s == StructureId::TwoMassLoad) {
    c.zero_for_structure(p.K_nM, ParameterField::K_nM);
  }
  if (s == StructureId::TwoMassComplete) {
    c.finite(p.K_mt, ParameterField::K_mt);
  } else {
    c.zero_for_structure(p.K_mt, ParameterField::K_mt);
  }
  if (has_integrator(s)) {
    // The correction divides by K_R (2.20): an integrator structure needs K_R > 0.
    if (c.finite(p.K_R, ParameterField::K_R) && !(p.K_R > 0.0F)) {
      c.fail(ParameterError::InconsistentWithStructure, ParameterField::K_R);
    }
  } else {
    c.zero_for_structure(p.K_R, ParameterField::K_R);
  }
}

void check_segments(const ParameterSet& p, Check& c) {
  if (p.segment_count < 1 || p.segment_count > kMaxSegments) {
    c.fail(ParameterError::OutOfRange, ParameterField::SegmentCount);
    return;
  }
  for (std::uint8_t j = 0; j < p.segment_count; ++j) {
    const LimitSegment& s = p.segments[j];
    if (!std::isfinite(s.e_start) || !std::isfinite(s.c) || !std::isfinite(s.p)) {
      c.fail(ParameterError::NotFinite, ParameterField::Segments, j);
      return;
    }
    if (s.c < 0.0F || s.p < 0.0F) {
      c.fail(ParameterError::OutOfRange, ParameterField::Segments, j);
      return;
    }
    if (j == 0 ? s.e_start != 0.0F : !(s.e_start > p.segments[j - 1].e_start)) {
      c.fail(ParameterError::NotOrdered, ParameterField::Segments, j);
      return;
    }
    if (j > 0) {
      // The limit is continuous in |e|: the previous segment ends where this one starts.
      const LimitSegment& prev = p.segments[j - 1];
      const float end_of_previous = prev.c + prev.p * s.e_start;
      const float start_of_this = s.c + s.p * s.e_start;
      if (std::fabs(end_of_previous - start_of_this) >
          kContinuityTolerance * std::fmax(1.0F, std::fabs(start_of_this))) {
        c.fail(ParameterError::Discontinuous, ParameterField::Segments, j);
        return;
      }
    }
  }
}

void check_limits(const ParameterSet& p, Check& c) {
  c.positive(p.i_max, ParameterField::i_max);
  if (is_speed_control(p.structure)) {
    c.non_negative(p.k_mn, ParameterField::k_mn);
    c.non_negative(p.n_max, ParameterField::n_max);
    return;
  }
  // Position structures need k_mn and n_max even without speed limiting: the controlled
  // stop ramps this limit to zero.
  c.positive(p.k_mn, ParameterField::k_mn);
  c.positive(p.n_max, ParameterField::n_max);
  if (p.speed_limit_mode == SpeedLimitMode::Segments) {
    check_segments(p, c);
  }
}

void check_supervisor(const ParameterSet& p, Check& c) {
  if (c.finite(p.travel_min, ParameterField::Travel) &&
      c.finite(p.travel_max, ParameterField::Travel) && !(p.travel_min < p.travel_max)) {
    c.fail(ParameterError::OutOfRange, ParameterField::Travel);
  }
  c.positive(p.max_speed, ParameterField::MaxSpeed);
  c.non_negative(p.command_timeout, ParameterField::CommandTimeout);
  c.positive(p.stop_ramp_time, ParameterField::StopRampTime);
}

}  // namespace

ValidationResult validate(const ParameterSet& p) {
  Check c;
  check_header(p, c);
  if (!c.result.ok()) {
    return c.result;
  }
  check_enumerations(p, c);
  if (!c.result.ok()) {
    return c.result;  // later checks rely on valid enumerations
  }
  check_plant(p, c);
  check_gains(p, c);
  check_limits(p, c);
  check_supervisor(p, c);
  return c.result;
}

const char* field_name(ParameterField f) {
  switch (f) {
    case ParameterField::None:
      return "none";
    case ParameterField::Magic:
      return "magic";
    case ParameterField::Version:
      return "version";
    case ParameterField::Size:
      return "size";
    case ParameterField::Crc:
      return "crc";
    case ParameterField::Structure:
      return "structure";
    case ParameterField::SpeedSource:
      return "speed_source";
    case ParameterField::DifferenceSamples:
      return "speed_difference_samples";
    case ParameterField::FaultAction:
      return "fault_action";
    case ParameterField::SpeedLimitMode:
      return "speed_limit";
    case ParameterField::SegmentCount:
      return "segment_count";
    case ParameterField::T_E:
      return "te";
    case ParameterField::T_theta:
      return "T_theta";
    case ParameterField::N_cap:
      return "N_cap";
    case ParameterField::k_t:
      return "k_t";
    case ParameterField::T_m:
      return "T_m";
    case ParameterField::phi:
      return "phi";
    case ParameterField::ObserverPoles:
      return "observer_poles";
    case ParameterField::k_i:
      return "k_i";
    case ParameterField::K_theta:
      return "K_theta";
    case ParameterField::K_nM:
      return "K_nM";
    case ParameterField::K_nL:
      return "K_nL";
    case ParameterField::K_mt:
      return "K_mt";
    case ParameterField::K_R:
      return "K_R";
    case ParameterField::K_w:
      return "K_w";
    case ParameterField::i_max:
      return "i_max";
    case ParameterField::n_max:
      return "n_max";
    case ParameterField::k_mn:
      return "k_mn";
    case ParameterField::Segments:
      return "speed_segments";
    case ParameterField::Travel:
      return "travel";
    case ParameterField::MaxSpeed:
      return "max_speed";
    case ParameterField::CommandTimeout:
      return "command_timeout";
    case ParameterField::StopRampTime:
      return "stop_ramp_time";
    case ParameterField::Reserved:
      return "reserved";
  }
  return "unknown";
}

const char* error_name(ParameterError e) {
  switch (e) {
    case ParameterError::None:
      return "ok";
    case ParameterError::BadMagic:
      return "not a slimo parameter set";
    case ParameterError::UnsupportedVersion:
      return "unsupported version";
    case ParameterError::WrongSize:
      return "wrong size";
    case ParameterError::BadCrc:
      return "CRC mismatch";
    case ParameterError::NotFinite:
      return "not a finite number";
    case ParameterError::OutOfRange:
      return "out of range";
    case ParameterError::InconsistentWithStructure:
      return "inconsistent with the structure";
    case ParameterError::NotOrdered:
      return "segments not ordered from |e| = 0";
    case ParameterError::Discontinuous:
      return "segments do not join (discontinuous limit)";
  }
  return "unknown";
}

}  // namespace slimo::firmware
