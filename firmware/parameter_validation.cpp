#include "firmware/parameter_validation.hpp"

#include <array>
#include <cmath>
#include <cstddef>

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
  if (!runs_on_firmware(p.structure)) {  // the structure table says which the law runs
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
      static_cast<std::uint8_t>(SpeedLimitMode::BrakingCurve)) {
    c.fail(ParameterError::OutOfRange, ParameterField::SpeedLimitMode);
  }
  if (p.reserved[0] != 0 || p.reserved[1] != 0) {
    c.fail(ParameterError::OutOfRange, ParameterField::Reserved);
  }
}

// N_cap counts the encoder's lines: a whole number in [1, 2^24] (5.16). A fraction or a huge
// value would make the position quantum a value no encoder gives.
void check_encoder_counts(float n, Check& c) {
  if (!c.positive(n, ParameterField::N_cap)) {
    return;
  }
  if (n < 1.0F || n > kMaxEncoderCounts) {
    c.fail(ParameterError::OutOfRange, ParameterField::N_cap);
  } else if (std::floor(n) != n) {
    c.fail(ParameterError::NotInteger, ParameterField::N_cap);
  }
}

void check_plant(const ParameterSet& p, Check& c) {
  if (c.positive(p.T_E, ParameterField::T_E) && p.T_E > kMaxSamplingPeriod) {
    c.fail(ParameterError::OutOfRange, ParameterField::T_E);
  }
  c.positive(p.T_theta, ParameterField::T_theta);
  check_encoder_counts(p.N_cap, c);
  if (is_two_mass(p.structure)) {
    c.positive(p.k_t, ParameterField::k_t);
  } else {
    c.non_negative(p.k_t, ParameterField::k_t);
  }
  c.non_negative(p.current_slew, ParameterField::CurrentSlew);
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

// The field code of each gain of the record, in Gain order.
constexpr std::array<ParameterField, kGainCount> kGainFields{
    ParameterField::k_i,  ParameterField::K_theta, ParameterField::K_nM, ParameterField::K_nL,
    ParameterField::K_mt, ParameterField::K_R,     ParameterField::K_w};

// A structure feeds back the gains of its row in the structure table and no other
// (6.95, 6.103, 6.104; 5.53, 5.106).
void check_gains(const ParameterSet& p, Check& c) {
  for (std::size_t i = 0; i < kGainCount; ++i) {
    const auto g = static_cast<Gain>(i);
    const float v = p.gains[g];
    const ParameterField f = kGainFields[i];
    if (find_gain(p.structure, g) == nullptr) {
      c.zero_for_structure(v, f);
    } else if (g == Gain::k_i) {
      c.positive(v, f);
    } else if (c.finite(v, f) && g == Gain::K_R && !(v > 0.0F)) {
      // The correction divides by K_R (2.20): an integrator structure needs K_R > 0.
      c.fail(ParameterError::InconsistentWithStructure, f);
    }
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

// The speed limiter's output w_lim = k_mn x_lim bounds e_n, the input of the speed
// feedback: k_mn is the sum of the speed gains, K_n (2.24) or K_nM + K_nL (6.81), so that x_lim
// is the speed it allows. Any other value limits a different speed than the one designed.
void check_speed_limiter_coefficient(const ParameterSet& p, Check& c) {
  const float sum = p.gains.K_nM + p.gains.K_nL;
  if (std::fabs(p.k_mn - sum) > kGainSumTolerance * std::fabs(sum)) {
    c.fail(ParameterError::InconsistentWithGains, ParameterField::k_mn);
  }
}

// The firmware reads segment_count segments; one written after them would be a segment the
// file gives and the drive ignores (a truncated list), so they must be zero.
void check_unused_segments(const ParameterSet& p, Check& c) {
  if (p.segment_count > kMaxSegments) {
    c.fail(ParameterError::OutOfRange, ParameterField::SegmentCount);
    return;
  }
  for (std::uint8_t j = p.segment_count; j < kMaxSegments; ++j) {
    const LimitSegment& s = p.segments[j];
    if (s.e_start != 0.0F || s.c != 0.0F || s.p != 0.0F) {
      c.fail(ParameterError::SegmentsBeyondCount, ParameterField::SegmentCount, j);
      return;
    }
  }
}

void check_speed_structure_limits(const ParameterSet& p, Check& c) {
  // No speed limiter runs: k_mn is either unused (0) or the designed sum.
  if (c.non_negative(p.k_mn, ParameterField::k_mn) && p.k_mn != 0.0F) {
    check_speed_limiter_coefficient(p, c);
  }
  c.non_negative(p.n_max, ParameterField::n_max);
}

// The braking curve (braking_curve.hpp) brakes the rigid drive's inertia T_m with phi i_b:
// both known, and i_b within the current limit. The two-mass axis' elastic modes are not in
// its kinematics.
void check_braking_curve(const ParameterSet& p, Check& c) {
  if (is_two_mass(p.structure)) {
    c.fail(ParameterError::InconsistentWithStructure, ParameterField::SpeedLimitMode);
  }
  c.positive(p.T_m, ParameterField::T_m);
  c.positive(p.phi, ParameterField::phi);
  if (c.positive(p.braking_current, ParameterField::BrakingCurrent) &&
      p.braking_current > p.i_max) {
    c.fail(ParameterError::OutOfRange, ParameterField::BrakingCurrent);
  }
}

void check_position_structure_limits(const ParameterSet& p, Check& c) {
  // Position structures need k_mn and n_max even without speed limiting: the controlled
  // stop ramps this limit to zero.
  if (c.positive(p.k_mn, ParameterField::k_mn)) {
    check_speed_limiter_coefficient(p, c);
  }
  c.positive(p.n_max, ParameterField::n_max);
  if (p.speed_limit_mode == SpeedLimitMode::Segments) {
    check_segments(p, c);
  }
  if (p.speed_limit_mode == SpeedLimitMode::BrakingCurve) {
    check_braking_curve(p, c);
  }
}

void check_limits(const ParameterSet& p, Check& c) {
  c.positive(p.i_max, ParameterField::i_max);
  if (is_speed_control(p.structure)) {
    check_speed_structure_limits(p, c);
  } else {
    check_position_structure_limits(p, c);
  }
  check_unused_segments(p, c);
  // Without the braking curve its current is no parameter of the set: 0, like unused segments.
  if (p.speed_limit_mode != SpeedLimitMode::BrakingCurve && p.braking_current != 0.0F) {
    c.fail(ParameterError::OutOfRange, ParameterField::BrakingCurrent);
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

ValidationResult validate_dac(int bits, float full_scale) {
  Check c;
  if (!dac_bits_valid(bits)) {
    c.fail(ParameterError::OutOfRange, ParameterField::DacBits);
  } else if (c.finite(full_scale, ParameterField::DacFullScale) &&
             !dac_full_scale_valid(full_scale)) {
    c.fail(ParameterError::OutOfRange, ParameterField::DacFullScale);
  }
  return c.result;
}

ValidationResult validate_for_dac(const ParameterSet& p, float full_scale) {
  Check c;
  // The DAC outputs w_1 up to its full scale; the current limiter bounds w_1 at k_i i_max
  // (2.2): beyond the full scale the converter, not the limiter, would cut the current.
  if (!(p.gains.k_i * p.i_max <= full_scale)) {
    c.fail(ParameterError::BeyondDac, ParameterField::i_max);
  }
  return c.result;
}

}  // namespace slimo::firmware
