#include "design/default_poles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "design/design_analysis.hpp"
#include "design/design_error.hpp"

namespace slimo::design {

namespace {

// The scan of k from 1 down: 2 % steps to the slowest scale tried, a hundredth of the thesis'.
constexpr double kScanStep = 0.98;
constexpr double kSlowestScale = 1e-2;
// Bisection steps between the first scale that fits and the faster one that did not.
constexpr int kBisectionSteps = 30;

Roots scaled(const Roots& poles, double k) {
  Roots out;
  out.reserve(poles.size());
  for (const auto& p : poles) {
    out.push_back(k * p);
  }
  return out;
}

// The design at scale k: its share of the quantization maxima, and whether it serves at all
// (designed, and its sampled loop stable: the two-mass structures are not for every k, 6.10.5).
struct Trial {
  double k = 1.0;
  double share = std::numeric_limits<double>::infinity();
  bool stable = false;
  [[nodiscard]] bool fits(double target) const { return stable && share <= target; }
};

Trial trial(DesignRequest r, const Roots& pattern, double k) {
  r.poles = scaled(pattern, k);
  Trial t{k};
  try {
    const DesignResult d = design_controller(r);
    t.share = quantization_share(d);
    t.stable = std::ranges::all_of(d.sampled_closed_loop_poles,
                                   [](const Complex& p) { return p.real() < 0.0; });
  } catch (const DesignError&) {
    t.stable = false;  // no design at this scale
  }
  return t;
}

// Rounded down to three significant digits: readable poles.
double rounded_down(double k) {
  const double digit = std::pow(10.0, std::floor(std::log10(k)) - 2.0);
  return std::floor(k / digit) * digit;
}

// The thesis bench the rule measures against, at the request's sampling period: the rigid
// drive of 5.3 or the axis of 6.6 (on the bench itself, at any T_E, the rule keeps the thesis'
// poles, as the thesis does when it changes T_E, fig. 5.29 d).
DesignRequest bench_of(DesignRequest r) {
  const bool two_mass = info(r.structure).plant == plant_models::PlantKind::TwoMass;
  r.plant = plant_models::preset(two_mass ? "two-mass" : "rigid").value();
  return r;
}

PoleChoice choice(std::string rule, double k, std::string reason) {
  return {std::move(rule), k, std::move(reason)};
}

// The largest k that fits, between `fits` and the faster `fails` (log bisection), rounded
// down when the rounded scale fits too.
double boundary(const DesignRequest& r, const Roots& pattern, double target, double fits,
                double fails) {
  double low = std::log(fits);
  double high = std::log(fails);
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double mid = 0.5 * (low + high);
    (trial(r, pattern, std::exp(mid)).fits(target) ? low : high) = mid;
  }
  const double k = std::exp(low);
  return trial(r, pattern, rounded_down(k)).fits(target) ? rounded_down(k) : k;
}

// The largest k <= 1 at which the design is stable and its largest fed-back gain takes no more
// than `target` of its quantization maximum. Never faster than the thesis' poles: they are
// its dimensioning of the loop against the current loop and the sampling, which a finer
// encoder does not change.
PoleChoice scale_for(const DesignRequest& r, const Roots& pattern, double target) {
  const Trial thesis = trial(r, pattern, 1.0);
  if (thesis.fits(target * (1 + 1e-9))) {
    if (std::abs(thesis.share - target) <= 1e-9 * target) {
      return choice("thesis", 1.0,
                    fmt::format("the thesis' poles: the gains take the share of their "
                                "quantization maxima the thesis bench takes ({:.3g}, 5.4.6)",
                                target));
    }
    return choice("ceiling", 1.0,
                  fmt::format("the thesis' poles, the fastest the rule gives: the gains take "
                              "{:.3g} of their quantization maxima, less than the thesis bench "
                              "({:.3g}, 5.4.6)",
                              thesis.share, target));
  }
  Trial best = thesis;  // the stable scale with the smallest share, should none fit
  for (double k = kScanStep; k >= kSlowestScale; k *= kScanStep) {
    const Trial t = trial(r, pattern, k);
    if (t.fits(target)) {
      const double fitted = boundary(r, pattern, target, k, k / kScanStep);
      return choice("quantization", fitted,
                    fmt::format("the thesis' poles x {:.3g}: the largest fed-back gain takes the "
                                "share of its quantization maximum the thesis bench takes "
                                "({:.3g}, 5.4.6)",
                                fitted, target));
    }
    if (t.stable && (!best.stable || t.share < best.share)) {
      best = t;
    }
  }
  return choice("smallest-share", best.k,
                fmt::format("the thesis' poles x {:.3g}: no scale of them keeps the gains within "
                            "the thesis bench's share ({:.3g}) of their quantization maxima "
                            "(5.4.6); this one takes the least, {:.3g}: a finer encoder or a "
                            "longer T_E would let them fit",
                            best.k, target, best.share));
}

}  // namespace

Roots thesis_poles(Structure s) {
  using namespace std::complex_literals;
  switch (s) {
    case Structure::Speed:  // 5.4.6
      return {-160.0};
    case Structure::Position:  // 5.5.6
      return {-80.0 + 80.0i, -80.0 - 80.0i};
    case Structure::PositionIntegrator: {  // 5.7.10.2: -rho, -rho +- j rho, rho = 160/3
      const double rho = 160.0 / 3.0;
      return {-rho, -rho + rho * 1i, -rho - rho * 1i};
    }
    case Structure::TwoMassComplete:  // 6.10.5
      return {-148.0, -148.0 + 74.0i, -148.0 - 74.0i, -148.0 + 148.0i, -148.0 - 148.0i};
    case Structure::TwoMassPartial:  // 6.12.2
      return {-148.0 + 74.0i, -148.0 - 74.0i, -148.0 + 148.0i, -148.0 - 148.0i};
    case Structure::TwoMassLoad:  // 6.14.2 b
      return {-56.0, -56.0 + 56.0i, -56.0 - 56.0i};
    case Structure::StateFeedback:
    case Structure::StateFeedbackIntegrator:
      break;
  }
  return {};
}

DesignRequest with_default_poles(DesignRequest r) {
  const Roots pattern = thesis_poles(r.structure);
  if (pattern.empty()) {
    throw DesignError(
        fmt::format("--poles is required for the {} structure: it has no thesis default",
                    info(r.structure).name));
  }
  const Trial bench = trial(bench_of(r), pattern, 1.0);
  if (bench.stable) {
    r.pole_choice = scale_for(r, pattern, bench.share);
  } else {
    // A request the bench does not serve (the continuous method on the two-mass axis ...):
    // the thesis' poles, and the design itself says what is wrong, as with given poles.
    r.pole_choice =
        choice("thesis", 1.0, "the thesis' poles (the rule cannot design this request)");
  }
  r.poles = scaled(pattern, r.pole_choice.scale);
  return r;
}

}  // namespace slimo::design
