#include "identification/current_model.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace slimo::identification {

namespace {

// The shares of the samples beyond which a saturation is said: the current not reaching its
// reference within an interval (its model is least sure there), w_1 at the current limit (the
// record holds the clipped w_1, which the current followed: only the excitation is poorer).
constexpr double kUnreachedShare = 0.01;
constexpr double kClippedShare = 0.2;
constexpr double kFitWarning = 1.0;  // counts rms

// The motor's speed at sample k from the counts either side, per-unit (n = T_theta dtheta/dt).
double motor_speed(const KnownDrive& d, const ExperimentRecord& r, std::size_t k) {
  const std::size_t before = k > 0 ? k - 1 : k;
  const std::size_t after = std::min(k + 1, r.size() - 1);
  if (after == before) {
    return 0.0;
  }
  const double moved = static_cast<double>(r.motor[after] - r.motor[before]) / d.plant.N_cap;
  return d.plant.T_theta * moved /
         (static_cast<double>(after - before) * static_cast<double>(d.parameters.T_E));
}

}  // namespace

std::vector<CurrentInterval> current_intervals(const KnownDrive& d, const ExperimentRecord& r) {
  const double T_E = static_cast<double>(d.parameters.T_E);
  const double k_i = static_cast<double>(d.parameters.gains.k_i);
  const double L = d.plant.r_a * d.plant.T_a;  // per-unit inductance
  std::vector<CurrentInterval> out(r.size());
  double i = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double reference = r.w1[k] / k_i;
    const double gap = reference - i;
    // L di/dt = u - phi n - r_a i, at the rise's mean current (5.8).
    const double drop = d.plant.phi * motor_speed(d, r, k) + d.plant.r_a * 0.5 * (i + reference);
    const double slope = (std::copysign(d.plant.u_max, gap) - drop) / L;
    const double rise = slope * gap > 0.0 ? std::min(T_E, gap / slope) : 0.0;
    const double end = rise < T_E ? reference : i + slope * rise;  // reached: held from there
    out[k] = {i, rise, rise > 0.0 ? slope : 0.0, end};
    i = end;
  }
  return out;
}

RampIntegrals integrals_of(const std::vector<CurrentInterval>& u, double T_E, double gain) {
  RampIntegrals out{std::vector<double>(u.size()), std::vector<double>(u.size())};
  double once = 0.0, twice = 0.0;
  // Adds a stretch of length h on which the input starts at `start` with slope `slope`.
  const auto add = [&](double h, double start, double slope) {
    twice += once * h + gain * (start * h * h / 2.0 + slope * h * h * h / 6.0);
    once += gain * (start * h + slope * h * h / 2.0);
  };
  for (std::size_t k = 0; k < u.size(); ++k) {
    out.once[k] = once;
    out.twice[k] = twice;
    add(u[k].rise, u[k].start, u[k].slope);
    add(T_E - u[k].rise, u[k].end, 0.0);
  }
  return out;
}

std::optional<std::string> saturation_warning(const KnownDrive& d, const ExperimentRecord& r) {
  const double T_E = static_cast<double>(d.parameters.T_E);
  const std::vector<CurrentInterval> current = current_intervals(d, r);
  const auto unreached = std::count_if(current.begin(), current.end(),
                                       [&](const CurrentInterval& c) { return c.rise >= T_E; });
  if (static_cast<double>(unreached) > kUnreachedShare * static_cast<double>(r.size())) {
    return fmt::format(
        "the bridge's voltage did not bring the current to w_1 / k_i within a sample in {} of "
        "{} intervals (the back-EMF at speed, or steps too large for the inductance): the "
        "current is least known there; lower the amplitude or the speed limit",
        unreached, r.size());
  }
  const double limit = static_cast<double>(d.parameters.gains.k_i * d.parameters.i_max);
  const auto clipped = std::count_if(r.w1.begin(), r.w1.end(),
                                     [&](double w) { return std::abs(w) >= 0.999 * limit; });
  if (static_cast<double>(clipped) > kClippedShare * static_cast<double>(r.size())) {
    return fmt::format(
        "w_1 was at the current limit in {} of {} samples: the centring loop and the "
        "excitation together ask for more than the drive gives, and the excitation is clipped; "
        "lower the amplitude or the centring gains",
        clipped, r.size());
  }
  return std::nullopt;
}

std::optional<std::string> residual_warning(double rms_counts, std::string_view model, double floor,
                                            std::string_view unlike) {
  if (!(rms_counts > kFitWarning)) {
    return std::nullopt;
  }
  return fmt::format(
      "the {} model fits the counts to {:.3g} counts rms (the quantization alone leaves {:.2g}): "
      "the axis is not that model ({}) or the experiment too fast for it; the estimates may be "
      "biased beyond their intervals",
      model, rms_counts, floor, unlike);
}

}  // namespace slimo::identification
