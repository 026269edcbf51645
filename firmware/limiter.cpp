#include "firmware/limiter.hpp"

#include <cmath>

namespace slimo::firmware {

LimiterOutput apply_limit(float e, float w_lim) {
  if (e > w_lim) {
    return {w_lim, true};
  }
  if (e < -w_lim) {
    return {-w_lim, true};
  }
  return {e, false};
}

float segment_limit(const LimitSegment* segments, std::uint8_t count, float e) {
  const float a = std::fabs(e);
  const LimitSegment* active = &segments[0];
  for (std::uint8_t j = 1; j < count && j < kMaxSegments; ++j) {
    if (a >= segments[j].e_start) {
      active = &segments[j];
    }
  }
  return active->c + active->p * a;  // (2.23)
}

float speed_limit(const ParameterSet& p, float e) {
  const float x_lim = p.speed_limit_mode == SpeedLimitMode::Segments
                          ? segment_limit(p.segments, p.segment_count, e)
                          : p.n_max;
  return p.k_mn * x_lim;  // (2.24)
}

}  // namespace slimo::firmware
