// Validation of a parameter set before the firmware accepts it (NVM, CAN, host tools).
// A rejected set names the offending field with a stable code; the drive stays disabled.
#pragma once

#include <cstdint>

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
};

struct ValidationResult {
  ParameterError error = ParameterError::None;
  ParameterField field = ParameterField::None;
  std::uint8_t index = 0;  // segment index for Segments errors
  [[nodiscard]] bool ok() const { return error == ParameterError::None; }
};

[[nodiscard]] ValidationResult validate(const ParameterSet& p);

// Names for the host tools and the docs (static strings, no allocation).
[[nodiscard]] const char* field_name(ParameterField f);
[[nodiscard]] const char* error_name(ParameterError e);

}  // namespace slimo::firmware
