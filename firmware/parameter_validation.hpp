// Validation of a parameter set before the firmware accepts it (NVM, CAN, host tools).
// A rejected set names the offending field with a stable code; the drive stays disabled.
#pragma once

#include <cstdint>

#include "firmware/enum_names.hpp"
#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

// Stable field codes (documented in the README's parameter table). Append only.
enum class ParameterField : std::uint8_t {
  None = 0,
  Magic,
  Version,
  Size,
  Crc,
  Structure,
  SpeedSource,
  DifferenceSamples,
  FaultAction,
  SpeedLimitMode,
  SegmentCount,
  T_E,
  T_theta,
  N_cap,
  k_t,
  T_m,
  phi,
  ObserverPoles,
  k_i,
  K_theta,
  K_nM,
  K_nL,
  K_mt,
  K_R,
  K_w,
  i_max,
  n_max,
  k_mn,
  Segments,
  Travel,
  MaxSpeed,
  CommandTimeout,
  StopRampTime,
  Reserved,
  DacBits,  // the board's converter, checked against the set at load (validate_for_dac)
  DacFullScale,
  BrakingCurrent,
  CurrentSlew,
};

enum class ParameterError : std::uint8_t {
  None = 0,
  BadMagic,
  UnsupportedVersion,
  WrongSize,
  BadCrc,
  NotFinite,
  OutOfRange,                 // sign or bound violated
  InconsistentWithStructure,  // a gain the structure cannot feed back is non-zero, or missing
  NotOrdered,                 // segments not starting at 0 and increasing
  Discontinuous,              // adjacent segments do not meet
  NotInteger,                 // a count stored as a float (N_cap) has a fraction
  InconsistentWithGains,      // k_mn differs from K_nM + K_nL (2.24, 6.81)
  SegmentsBeyondCount,        // a segment after segment_count is not all zero
  BeyondDac,                  // k_i i_max exceeds the DAC's full scale: w_1 would clip
};

struct ValidationResult {
  ParameterError error = ParameterError::None;
  ParameterField field = ParameterField::None;
  std::uint8_t index = 0;  // segment index for Segments errors
  [[nodiscard]] bool ok() const { return error == ParameterError::None; }
};

// The encoder's counts per nominal displacement: a whole number a float32 holds exactly.
inline constexpr float kMaxEncoderCounts = 16777216.0F;  // 2^24
// |k_mn - (K_nM + K_nL)| <= this times |K_nM + K_nL|: float32 rounding of the gains and of a
// file's decimal text, far below any deliberate change of the limiter.
inline constexpr float kGainSumTolerance = 1e-4F;

// The one range of the drive's current-reference DAC (the board, the SIL, the scenario files
// and every CLI flag): signed codes of kDacBitsMin..kDacBitsMax bits, full scale (w_1 at the
// largest code, per-unit) in (0, kMaxDacFullScale].
inline constexpr int kDacBitsMin = 2;
inline constexpr int kDacBitsMax = 24;
inline constexpr float kMaxDacFullScale = 1000.0F;

[[nodiscard]] constexpr bool dac_bits_valid(int bits) {
  return bits >= kDacBitsMin && bits <= kDacBitsMax;
}
[[nodiscard]] constexpr bool dac_full_scale_valid(float full_scale) {
  return full_scale > 0.0F && full_scale <= kMaxDacFullScale;  // false for NaN
}

[[nodiscard]] ValidationResult validate(const ParameterSet& p);

// The DAC settings alone (fields dac_bits, dac_full_scale).
[[nodiscard]] ValidationResult validate_dac(int bits, float full_scale);

// A valid set against the DAC that outputs its w_1: the current limit k_i i_max must be
// expressible, or the limiter's bound would be clipped by the converter unnoticed (field
// i_max, BeyondDac). The drive checks it at every load.
[[nodiscard]] ValidationResult validate_for_dac(const ParameterSet& p, float full_scale);

}  // namespace slimo::firmware

// Names for the host tools and the docs (name_of, static strings, no allocation).
namespace slimo {

template <>
struct EnumNames<firmware::ParameterField> {
  static constexpr std::array entries{
      EnumName{firmware::ParameterField::None, "none"},
      EnumName{firmware::ParameterField::Magic, "magic"},
      EnumName{firmware::ParameterField::Version, "version"},
      EnumName{firmware::ParameterField::Size, "size"},
      EnumName{firmware::ParameterField::Crc, "crc"},
      EnumName{firmware::ParameterField::Structure, "structure"},
      EnumName{firmware::ParameterField::SpeedSource, "speed_source"},
      EnumName{firmware::ParameterField::DifferenceSamples, "speed_difference_samples"},
      EnumName{firmware::ParameterField::FaultAction, "fault_action"},
      EnumName{firmware::ParameterField::SpeedLimitMode, "speed_limit"},
      EnumName{firmware::ParameterField::SegmentCount, "segment_count"},
      EnumName{firmware::ParameterField::T_E, "te"},
      EnumName{firmware::ParameterField::T_theta, "T_theta"},
      EnumName{firmware::ParameterField::N_cap, "N_cap"},
      EnumName{firmware::ParameterField::k_t, "k_t"},
      EnumName{firmware::ParameterField::T_m, "T_m"},
      EnumName{firmware::ParameterField::phi, "phi"},
      EnumName{firmware::ParameterField::ObserverPoles, "observer_poles"},
      EnumName{firmware::ParameterField::k_i, "k_i"},
      EnumName{firmware::ParameterField::K_theta, "K_theta"},
      EnumName{firmware::ParameterField::K_nM, "K_nM"},
      EnumName{firmware::ParameterField::K_nL, "K_nL"},
      EnumName{firmware::ParameterField::K_mt, "K_mt"},
      EnumName{firmware::ParameterField::K_R, "K_R"},
      EnumName{firmware::ParameterField::K_w, "K_w"},
      EnumName{firmware::ParameterField::i_max, "i_max"},
      EnumName{firmware::ParameterField::n_max, "n_max"},
      EnumName{firmware::ParameterField::k_mn, "k_mn"},
      EnumName{firmware::ParameterField::Segments, "speed_segments"},
      EnumName{firmware::ParameterField::Travel, "travel"},
      EnumName{firmware::ParameterField::MaxSpeed, "max_speed"},
      EnumName{firmware::ParameterField::CommandTimeout, "command_timeout"},
      EnumName{firmware::ParameterField::StopRampTime, "stop_ramp_time"},
      EnumName{firmware::ParameterField::Reserved, "reserved"},
      EnumName{firmware::ParameterField::DacBits, "dac_bits"},
      EnumName{firmware::ParameterField::DacFullScale, "dac_full_scale"},
      EnumName{firmware::ParameterField::BrakingCurrent, "braking_current"},
      EnumName{firmware::ParameterField::CurrentSlew, "current_slew"},
  };
};

template <>
struct EnumNames<firmware::ParameterError> {
  static constexpr std::array entries{
      EnumName{firmware::ParameterError::None, "ok"},
      EnumName{firmware::ParameterError::BadMagic, "not a slimo parameter set"},
      EnumName{firmware::ParameterError::UnsupportedVersion, "unsupported version"},
      EnumName{firmware::ParameterError::WrongSize, "wrong size"},
      EnumName{firmware::ParameterError::BadCrc, "CRC mismatch"},
      EnumName{firmware::ParameterError::NotFinite, "not a finite number"},
      EnumName{firmware::ParameterError::OutOfRange, "out of range"},
      EnumName{firmware::ParameterError::InconsistentWithStructure,
               "inconsistent with the structure"},
      EnumName{firmware::ParameterError::NotOrdered, "segments not ordered from |e| = 0"},
      EnumName{firmware::ParameterError::Discontinuous,
               "segments do not join (discontinuous limit)"},
      EnumName{firmware::ParameterError::NotInteger, "not a whole number"},
      EnumName{firmware::ParameterError::InconsistentWithGains,
               "inconsistent with the gains (k_mn = K_nM + K_nL, 2.24, 6.81)"},
      EnumName{firmware::ParameterError::SegmentsBeyondCount,
               "segments given beyond segment_count"},
      EnumName{firmware::ParameterError::BeyondDac,
               "k_i i_max beyond the DAC's full scale (w_1 would clip)"},
  };
};

}  // namespace slimo
