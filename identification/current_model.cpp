#include "identification/current_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

// The analog loop over one sample interval, emulated as the SIL's real variant runs it
// (sil/hysteresis_current_loop.hpp): the comparator flips when s = w_1 - k_i i leaves the
// band +-delta_sh (5.6), the bridge holds +-u_max between flips, and on each piece the current
// follows L di/dt = u - phi n - r_a i exactly, an exponential towards (u - phi n) / r_a (5.8).
class AnalogLoop {
 public:
  explicit AnalogLoop(const KnownDrive& d)
      : T_a_(d.plant.T_a),
        r_a_(d.plant.r_a),
        phi_(d.plant.phi),
        u_max_(d.plant.u_max),
        T_E_(static_cast<double>(d.parameters.T_E)),
        k_i_(static_cast<double>(d.parameters.gains.k_i)),
        half_band_(d.plant.delta_sh / k_i_) {}

  // The interval that starts now with the reference w_1 and the motor's speed n over it.
  CurrentInterval interval(double w1, double n) {
    const double middle = w1 / k_i_;
    if (i_ <= middle - half_band_) {  // s >= delta_sh: the comparator re-decides (5.6)
      comparator_ = +1;
    } else if (i_ >= middle + half_band_) {
      comparator_ = -1;
    }
    CurrentInterval out{i_, T_E_, 0.0, 0.0};
    double t = 0.0, area = 0.0;
    bool risen = false;
    // Bounded: a flip takes at least the time the full band takes at the largest slope, but a
    // hostile record (a band of nothing) must not hang the fit.
    for (int piece = 0; piece < kMostPieces && t < T_E_; ++piece) {
      const double edge = middle + comparator_ * half_band_;  // where the comparator flips
      const double target = (comparator_ * u_max_ - phi_ * n) / r_a_;
      const double h = std::min(T_E_ - t, time_to(edge, target));
      const double decay = std::exp(-h / T_a_);
      area += target * h + (i_ - target) * T_a_ * (1.0 - decay);  // the piece's integral
      i_ = target + (i_ - target) * decay;
      t += h;
      if (t < T_E_) {
        i_ = edge;  // the flip's instant, exactly
        comparator_ = -comparator_;
        if (!risen) {  // the current reached the band: the rise is over
          risen = true;
          out.rise = t;
          out.slope = t > 0.0 ? (i_ - out.start) / t : 0.0;  // the rise's chord
        }
      }
    }
    if (!risen) {
      out.slope = (i_ - out.start) / T_E_;
      out.end = i_;
      return out;
    }
    // Held from the rise on at the level that gives the interval the loop's own integral: the
    // ripple's partial period included (the input the mechanics integrates, 4.11).
    const double ramp = out.rise * (out.start + 0.5 * out.slope * out.rise);
    out.end = (area - ramp) / (T_E_ - out.rise);
    return out;
  }

 private:
  static constexpr int kMostPieces = 10000;

  // The time the current takes from i_ to `edge` on its exponential towards `target`; infinite
  // when it never gets there.
  [[nodiscard]] double time_to(double edge, double target) const {
    const double from = i_ - target, to = edge - target;
    if (!(from * to > 0.0) || !(std::abs(to) < std::abs(from))) {
      return (edge - i_) * comparator_ <= 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    }
    return T_a_ * std::log(from / to);
  }

  double T_a_, r_a_, phi_, u_max_, T_E_, k_i_, half_band_;
  double i_ = 0.0;
  int comparator_ = +1;  // as the SIL's loop starts
};

// The interval with the board's measured mean current: its level from the measurement (the
// integral the mechanics sees, whatever the loop's real electrical constants), its shape from
// the emulation (the rise, which a mean alone does not say: it moves the position within the
// interval, not the speed after it). A current that did not reach its band is a ramp whose
// slope gives the measured mean from the emulated start.
CurrentInterval with_mean(CurrentInterval c, double mean, double T_E) {
  if (c.rise >= T_E) {
    c.slope = 2.0 * (mean - c.start) / T_E;
    c.end = c.start + c.slope * T_E;
    return c;
  }
  const double ramp = c.rise * (c.start + 0.5 * c.slope * c.rise);
  c.end = (mean * T_E - ramp) / (T_E - c.rise);
  return c;
}

}  // namespace

std::vector<CurrentInterval> current_intervals(const KnownDrive& d, const ExperimentRecord& r) {
  std::vector<CurrentInterval> out(r.size());
  AnalogLoop loop(d);
  const bool measured = r.current.size() == r.size();
  const double T_E = static_cast<double>(d.parameters.T_E);
  for (std::size_t k = 0; k < r.size(); ++k) {
    out[k] = loop.interval(r.w1[k], motor_speed(d, r, k));
    if (measured) {
      out[k] = with_mean(out[k], r.current[k], T_E);
    }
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
