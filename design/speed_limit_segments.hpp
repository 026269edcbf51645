// Variable speed-limit segments below the ideal braking characteristic (thesis 5.6.4-5.6.8).
//
// Ideal characteristic (5.93): |n_lim| = sqrt(2 T_theta / T_m * phi * i_lim * |e|), i.e. the
// position error needed to brake from n to rest with the current at its limit:
//   e(n) = n^2 T_m / (2 T_theta phi i_lim).
// Segments x_lim = c_j + p_j |e| (2.23, 2.27) join corner points placed below it with a
// margin of about 10 % on the current (speeds at ~95 % of the ideal curve, 5.6.8), starting
// at the minimum n_lim,min = k_i m_r,max / (k_mn phi) for |e| = 0 (so that the drive can hold
// the resistant torque out of speed limitation), and end on a flat segment at n_max.
// The corner speeds halve from n_max down (fig. 5.22: 0.8, 0.4, 0.2, 0.1, 0.05).
#pragma once

#include <vector>

namespace slimo::design {

struct SpeedLimitSegment {
  double e_start = 0.0;  // |e| where the segment starts (e_{j-1} of 2.27)
  double c = 0.0;        // x_lim = c + p |e|
  double p = 0.0;
};

struct SegmentRequest {
  double i_lim = 1.0;    // current limit used for braking
  double m_r_max = 1.0;  // largest resistant torque to hold
  double k_i = 1.0;      // current coefficient
  double k_mn = 0.0;     // speed-limiter coefficient: K_n (rigid) or K_nM + K_nL (6.81)
  double n_max = 0.8;    // top speed limit
  int count = 6;         // number of segments, the flat one included
  double T_m = 0.278;    // inertia time constant (T_M + T_L for the two-mass axis)
  double T_theta = 6.316e-3;
  double phi = 1.0;
  double current_margin = 0.9;  // braking planned with 90 % of i_lim (5.6.8)
};

// Position error at which the ideal characteristic allows speed n (5.93).
[[nodiscard]] double ideal_braking_error(double n, double T_m, double T_theta, double phi,
                                         double i_lim);

// Throws DesignError naming the impossible request (n_lim,min above the first corner, ...).
[[nodiscard]] std::vector<SpeedLimitSegment> speed_limit_segments(const SegmentRequest& r);

// x_lim for |e| on a segment table (2.27); the table is ordered by e_start, starting at 0.
[[nodiscard]] double segment_limit(const std::vector<SpeedLimitSegment>& segments, double e);

}  // namespace slimo::design
