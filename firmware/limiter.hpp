// The limiters of the chain (thesis 2.2, 2.4.2).
//
// A limiter L_i passes its input e_i and clips it to +-w_lim (2.2). Its limit is either fixed
// or variable by segments of the control error e: x_lim = c_j + p_j |e| for
// e_{j-1} <= |e| < e_j (2.23, 2.27), scaled to the limiter's units by w_lim = k_mi x_lim
// (2.24); the same limit holds for both signs of e and of e_i (double symmetry, 2.25-2.26).
#pragma once

#include <cstdint>

#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

struct LimiterOutput {
  float w = 0.0F;       // output w_i
  bool active = false;  // e_i was clipped
};

// w_i = clamp(e_i, -w_lim, +w_lim) (2.2); w_lim >= 0.
[[nodiscard]] LimiterOutput apply_limit(float e, float w_lim);

// x_lim(|e|) on a table of `count` segments ordered by e_start from 0 (2.27). Bounded loop.
[[nodiscard]] float segment_limit(const LimitSegment* segments, std::uint8_t count, float e);

// The speed limiter's w_lim (2.24): k_mn times the fixed n_max or the segment value.
[[nodiscard]] float speed_limit(const ParameterSet& p, float e);

}  // namespace slimo::firmware
