#include "firmware/identification_set.hpp"

#include <cmath>

#include "firmware/crc32.hpp"

namespace slimo::firmware {

std::uint32_t compute_crc(const IdentificationSet& s) {
  return crc32_before_crc(s);
}

void seal(IdentificationSet& s) {
  s.magic = kIdentificationMagic;
  s.crc = compute_crc(s);
}

namespace {

// v in (0, most], false for NaN.
bool positive_up_to(float v, float most) {
  return v > 0.0F && v <= most;
}

bool non_negative_finite(float v) {
  return std::isfinite(v) && v >= 0.0F;
}

IdentificationField validate_shape(const IdentificationSet& s, const ParameterSet& p) {
  const float nyquist = 0.5F / p.T_E;
  switch (s.kind) {
    case ExcitationKind::Steps:
    case ExcitationKind::Prbs:
      if (!(s.period >= p.T_E && s.period <= s.duration)) {
        return IdentificationField::Period;
      }
      return IdentificationField::None;
    case ExcitationKind::Chirp:
      if (!(s.f_start > 0.0F && s.f_start < s.f_end && s.f_end <= nyquist)) {
        return IdentificationField::Frequencies;
      }
      return IdentificationField::None;
  }
  return IdentificationField::Kind;
}

}  // namespace

IdentificationField validate(const IdentificationSet& s, const ParameterSet& p, float theta_0) {
  using F = IdentificationField;
  if (s.magic != kIdentificationMagic) {
    return F::Magic;
  }
  if (s.crc != compute_crc(s)) {
    return F::Crc;
  }
  if (s.kind != ExcitationKind::Steps && s.kind != ExcitationKind::Prbs &&
      s.kind != ExcitationKind::Chirp) {
    return F::Kind;
  }
  if (s.reserved[0] != 0 || s.reserved[1] != 0 || s.reserved[2] != 0) {
    return F::Reserved;
  }
  // The excitation alone must fit in the current limit: the centring adds to it, clamped.
  if (!positive_up_to(s.amplitude, p.gains.k_i * p.i_max)) {
    return F::Amplitude;
  }
  if (!positive_up_to(s.duration, kMaxIdentificationDuration)) {
    return F::Duration;
  }
  if (!(s.travel > 0.0F && theta_0 - s.travel >= p.travel_min &&
        theta_0 + s.travel <= p.travel_max)) {
    return F::Travel;
  }
  if (!positive_up_to(s.speed_limit, p.max_speed)) {
    return F::SpeedLimit;
  }
  if (!non_negative_finite(s.k_p) || !non_negative_finite(s.k_d)) {
    return F::Centring;
  }
  return validate_shape(s, p);
}

}  // namespace slimo::firmware
