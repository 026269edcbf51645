#include "design/speed_limit_segments.hpp"

#include <cmath>

#include <fmt/format.h>

#include "design/design_error.hpp"

namespace slimo::design {

double ideal_braking_error(double n, double T_m, double T_theta, double phi, double i_lim) {
  return n * n * T_m / (2.0 * T_theta * phi * i_lim);  // (5.93)
}

std::vector<SpeedLimitSegment> speed_limit_segments(const SegmentRequest& r) {
  const std::pair<const char*, double> positive[] = {
      {"i_max", r.i_lim},     {"k_mn", r.k_mn}, {"n_max", r.n_max}, {"T_m", r.T_m},
      {"T_theta", r.T_theta}, {"phi", r.phi},   {"k_i", r.k_i}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw DesignError(
          fmt::format("speed-limit segments: {} = {} must be finite and > 0", name, value));
    }
  }
  if (r.count < 1 || r.count > 16) {
    throw DesignError(
        fmt::format("speed-limit segments: {} segments requested, 1 to 16 allowed", r.count));
  }
  if (!(r.m_r_max >= 0.0) || !(r.current_margin > 0.0 && r.current_margin <= 1.0)) {
    throw DesignError("speed-limit segments: m_r_max must be >= 0 and the margin in (0, 1]");
  }
  if (r.count == 1) {
    return {{0.0, r.n_max, 0.0}};
  }
  const double n_min = r.k_i * r.m_r_max / (r.k_mn * r.phi);  // n_lim,min (5.6.8)
  // Corner speeds n_max / 2^j, smallest first; each at the shifted ideal error (5.93, 5.6.8).
  std::vector<std::pair<double, double>> corners{{0.0, n_min}};
  for (int j = r.count - 2; j >= 0; --j) {
    const double n = r.n_max / std::pow(2.0, j);
    const double e = ideal_braking_error(n, r.T_m, r.T_theta, r.phi, r.i_lim * r.current_margin);
    corners.emplace_back(e, n);
  }
  if (corners[1].second <= n_min) {
    throw DesignError(fmt::format(
        "speed-limit segments: the minimum speed limit n_lim,min = k_i m_r,max / (k_mn phi) = "
        "{:.4g} is not below the lowest corner speed {:.4g}; use fewer segments, a larger n_max "
        "or a smaller m_r,max",
        n_min, corners[1].second));
  }
  std::vector<SpeedLimitSegment> segments;
  for (std::size_t j = 0; j + 1 < corners.size(); ++j) {
    const auto [e0, n0] = corners[j];
    const auto [e1, n1] = corners[j + 1];
    const double p = (n1 - n0) / (e1 - e0);
    segments.push_back({e0, n0 - p * e0, p});
  }
  segments.push_back({corners.back().first, r.n_max, 0.0});  // flat at n_max
  return segments;
}

double segment_limit(const std::vector<SpeedLimitSegment>& segments, double e) {
  const double a = std::abs(e);
  const SpeedLimitSegment* active = &segments.front();
  for (const auto& s : segments) {
    if (a >= s.e_start) {
      active = &s;
    }
  }
  return active->c + active->p * a;  // (2.23), double symmetry (2.25)
}

}  // namespace slimo::design
