// The current the identification feeds its models: the analog loop emulated over the record
// against an independent fine Runge-Kutta integration of the same circuit and comparator.
#include "identification/current_model.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/support/firmware_sets.hpp"

namespace slimo::identification {
namespace {

KnownDrive known_drive() {
  KnownDrive d;
  d.plant = *plant_models::preset("rigid");
  d.parameters = testing::firmware_set(testing::bench_spec());
  return d;
}

// L di/dt = u - phi n - r_a i with the comparator on s = w_1 - k_i i (5.6, 5.8), RK4 at a
// 20000th of T_E, each flip's instant found by bisection on the step: the current's integral
// over each interval, its value at each interval's start and its first flip.
struct Reference {
  std::vector<double> area, start, first_flip;
};

Reference integrated(const KnownDrive& d, const std::vector<double>& w1, double n) {
  const plant_models::PlantParameters& p = d.plant;
  const double T_E = static_cast<double>(d.parameters.T_E);
  const double k_i = static_cast<double>(d.parameters.gains.k_i);
  const int steps = 20000;
  const double h = T_E / steps;
  Reference out;
  double i = 0.0;
  int comparator = +1;
  for (const double w : w1) {
    const double s0 = w - k_i * i;
    comparator = s0 >= p.delta_sh ? +1 : s0 <= -p.delta_sh ? -1 : comparator;
    out.start.push_back(i);
    out.first_flip.push_back(T_E);
    double area = 0.0;
    // di/dt = c - i / T_a; its integral over a step is (c dt - the step's change) T_a.
    const auto c = [&] { return (comparator * p.u_max - p.phi * n) / (p.r_a * p.T_a); };
    const auto step = [&](double x, double dt, double& integral) {
      const auto f = [&](double y) { return c() - y / p.T_a; };
      const double k1 = f(x), k2 = f(x + dt / 2 * k1), k3 = f(x + dt / 2 * k2), k4 = f(x + dt * k3);
      const double next = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      integral = (c() * dt - (next - x)) * p.T_a;
      return next;
    };
    double t = 0.0;
    while (t < T_E - 1e-15) {
      const double dt = std::min(h, T_E - t);
      double integral = 0.0;
      const double next = step(i, dt, integral);
      const double edge = (w + comparator * p.delta_sh) / k_i;  // where the comparator flips
      if ((next - edge) * comparator >= 0.0) {
        double lo = 0.0, hi = dt;
        for (int b = 0; b < 60; ++b) {
          const double mid = 0.5 * (lo + hi);
          double unused = 0.0;
          ((step(i, mid, unused) - edge) * comparator >= 0.0 ? hi : lo) = mid;
        }
        double part = 0.0;
        step(i, hi, part);
        area += part;
        t += hi;
        i = edge;
        if (out.first_flip.back() == T_E) {
          out.first_flip.back() = t;
        }
        comparator = -comparator;
        continue;
      }
      area += integral;
      i = next;
      t += dt;
    }
    out.area.push_back(area);
  }
  return out;
}

double area_of(const CurrentInterval& c, double T_E) {
  return c.rise * (c.start + 0.5 * c.slope * c.rise) + (T_E - c.rise) * c.end;
}

TEST(CurrentModel, TheEmulatedAnalogLoopCarriesTheRipplesPhaseAcrossIntervals) {
  const KnownDrive d = known_drive();
  const double T_E = static_cast<double>(d.parameters.T_E);
  const double k_i = static_cast<double>(d.parameters.gains.k_i);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> level(-0.4, 0.4);
  for (const int counts_per_sample : {0, 3, -7}) {
    ExperimentRecord r;
    r.T_E = T_E;
    double w = 0.0;
    for (int k = 0; k < 120; ++k) {
      if (k % 7 == 0 || k % 11 == 0) {  // steps, and holds over several intervals
        w = k_i * level(rng);
      }
      r.w1.push_back(w);
      r.motor.push_back(static_cast<std::int64_t>(k) * counts_per_sample);
    }
    r.load = r.motor;
    const double n = d.plant.T_theta * counts_per_sample / (d.plant.N_cap * T_E);
    const Reference ref = integrated(d, r.w1, n);
    const std::vector<CurrentInterval> model = current_intervals(d, r);
    const double band = 2.0 * d.plant.delta_sh / k_i;
    // Interval 0 starts at rest; the speed from the counts is one-sided at the ends.
    for (std::size_t k = 1; k + 1 < model.size(); ++k) {
      EXPECT_NEAR(model[k].start, ref.start[k], 1e-8 * band) << counts_per_sample << " " << k;
      EXPECT_NEAR(area_of(model[k], T_E), ref.area[k], 1e-8 * band * T_E)
          << counts_per_sample << " " << k;
      EXPECT_NEAR(model[k].rise, ref.first_flip[k], 1e-9 * T_E) << counts_per_sample << " " << k;
    }
  }
}

// A record with the board's measured current: each interval's integral is the measured mean's
// (whatever the emulation would make of w_1), its rise the emulation's; a current that does
// not reach its band within the interval ramps to the measured mean from its emulated start.
TEST(CurrentModel, AMeasuredCurrentSetsEachIntervalsIntegral) {
  const KnownDrive d = known_drive();
  const double T_E = static_cast<double>(d.parameters.T_E);
  ExperimentRecord r;
  r.T_E = T_E;
  for (int k = 0; k < 40; ++k) {
    r.w1.push_back(k % 10 < 5 ? 0.3 : -0.3);
    r.motor.push_back(0);
    r.current.push_back(0.01 * (k % 7) + (k % 10 < 5 ? 0.25 : -0.25));
  }
  r.load = r.motor;
  const std::vector<CurrentInterval> emulated = [&] {
    ExperimentRecord w = r;
    w.current.clear();
    return current_intervals(d, w);
  }();
  const std::vector<CurrentInterval> measured = current_intervals(d, r);
  ASSERT_EQ(measured.size(), r.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_NEAR(area_of(measured[k], T_E), r.current[k] * T_E, 1e-12) << k;
    EXPECT_EQ(measured[k].rise, emulated[k].rise) << k;
    EXPECT_EQ(measured[k].start, emulated[k].start) << k;
  }
  // A record of w_1 steps the current cannot follow within a sample (a 40-fold inductance).
  KnownDrive slow = d;
  slow.plant.T_a *= 40.0;
  for (const auto& c : current_intervals(slow, r)) {
    EXPECT_EQ(c.rise, T_E);
  }
  const std::vector<CurrentInterval> ramps = current_intervals(slow, r);
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_NEAR(area_of(ramps[k], T_E), r.current[k] * T_E, 1e-12) << k;
  }
}

}  // namespace
}  // namespace slimo::identification
