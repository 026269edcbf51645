// The two-mass axis identified from the drive's own experiment in the SIL (a PRBS of the
// current held near the start), which sees only what the drive sees (both encoders' counts,
// its w_1), on axes drawn at random within the ranges of issue 17 (T_M + T_L 0.1-1 s, T_L / T_M
// 0.05-1, k_t 3-30, delta_0 0.01-0.2, the load's Coulomb friction 0-0.05), with the real analog
// loop, the load's sticking friction and the encoders' quantization. Targets: the resonance
// and the antiresonance within 2 %, T_M, T_L and k_t within 5 %, delta_0 within 30 %; an axis
// whose estimate misses them says why (its load sticks, or the model does not fit).
#include "identification/two_mass_identification.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "identification/frequency_response.hpp"
#include "identification/twist_oscillator.hpp"
#include "sil/hybrid_simulation.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::identification {
namespace {

struct Axis {
  double T_M = 0.266, T_L = 0.012, k_t = 10.4, delta_0 = 0.4, coulomb = 0.0;
};

KnownDrive known_drive() {
  KnownDrive d;
  d.plant = *plant_models::preset("two-mass");
  d.parameters = testing::firmware_set(testing::bench_spec());  // k_i, T_E, the current limit
  return d;
}

plant_models::PlantParameters plant_of(const Axis& a) {
  plant_models::PlantParameters p = known_drive().plant;
  p.T_M = a.T_M;
  p.T_L = a.T_L;
  p.k_t = a.k_t;
  p.delta_0 = a.delta_0;
  return p;
}

sil::SimulationResult run_experiment(const Axis& a, const firmware::ParameterSet& parameters) {
  sil::HybridSetup s;
  s.plant = plant_of(a);
  s.friction = {0.0, a.coulomb, a.coulomb};
  s.parameters = parameters;
  s.duration = 3.05;
  s.identification = two_mass_experiment();
  return sil::run_hybrid(s);
}

ExperimentRecord experiment(const Axis& a) {
  const KnownDrive d = known_drive();
  const sil::SimulationResult r = run_experiment(a, d.parameters);
  EXPECT_TRUE(r.faults.empty());
  return record_of(r.identification, static_cast<double>(d.parameters.T_E));
}

Axis draw(std::mt19937& rng, double largest_coulomb) {
  std::uniform_real_distribution<double> total(0.1, 1.0), ratio(0.05, 1.0), k_t(3.0, 30.0),
      delta_0(0.01, 0.2), coulomb(0.0, largest_coulomb);
  const double J = total(rng), r = ratio(rng);
  return {J / (1.0 + r), J * r / (1.0 + r), k_t(rng), delta_0(rng), coulomb(rng)};
}

// What misses the targets, empty when none does.
std::string misses(const Axis& a, const TwoMassIdentification& id) {
  const plant_models::TwoMassEigenfrequencies f =
      plant_models::two_mass_eigenfrequencies(plant_of(a));
  const TwoMassMechanics truth{a.T_M,     a.T_L, a.k_t,     a.delta_0,  // the load's friction
                               a.coulomb, 0.0,   f.omega_0, f.omega_0L};
  std::string out;
  for (const DesignAccuracy& target : kDesignAccuracies) {
    const double found = id.estimate.*target.member, wanted = truth.*target.member;
    if (!(std::abs(found / wanted - 1.0) <= target.needed)) {
      out += fmt::format(" {} {:.4g} for {:.4g};", target.name, found, wanted);
    }
  }
  return out;
}

std::string axis_name(const Axis& a) {
  return fmt::format("T_M {:.3f} T_L {:.4f} k_t {:.2f} delta_0 {:.3f} coulomb {:.4f}:", a.T_M,
                     a.T_L, a.k_t, a.delta_0, a.coulomb);
}

bool says_why(const TwoMassIdentification& id) {
  for (const auto& w : id.warnings) {
    if (w.find("the load sticks") != std::string::npos ||
        w.find("delta_0 comes out high") != std::string::npos ||
        w.find("% only (95 %)") != std::string::npos || w.find("counts rms") != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(TwoMassIdentification, FrictionlessRandomAxesMeetEveryTarget) {
  std::mt19937 rng(1790);
  for (int k = 0; k < 12; ++k) {
    const Axis a = draw(rng, 0.0);
    const ExperimentRecord r = experiment(a);
    const TwoMassIdentification id = identify_two_mass(known_drive(), r);
    EXPECT_EQ(misses(a, id), "") << axis_name(a) << ::testing::PrintToString(id.warnings);
    EXPECT_FALSE(says_why(id)) << axis_name(a) << ::testing::PrintToString(id.warnings);
    EXPECT_LT(id.rms_residual, 0.8) << "counts: near the quantization's 0.41 on the twist";
    EXPECT_LT(std::abs(id.estimate.coulomb), 3.0 * id.half_width.coulomb + 1e-3);
  }
}

// The load's dry friction biases the inertias' split where the load sticks at its reversals:
// every estimate meets the targets, or a warning says why.
TEST(TwoMassIdentification, WithTheLoadsFrictionEachAxisMeetsTheTargetsOrSaysWhy) {
  std::mt19937 rng(1791);
  int warned = 0;
  constexpr int kAxes = 24;
  for (int k = 0; k < kAxes; ++k) {
    const Axis a = draw(rng, 0.05);
    const TwoMassIdentification id = identify_two_mass(known_drive(), experiment(a));
    const bool why = says_why(id);
    warned += why ? 1 : 0;
    if (!why) {
      EXPECT_EQ(misses(a, id), "") << axis_name(a) << ::testing::PrintToString(id.warnings);
      EXPECT_NEAR(id.estimate.coulomb, a.coulomb, std::max(0.15 * a.coulomb, 0.003))
          << axis_name(a);
    }
  }
  // Measured: about 40 % of such axes (the friction up to 0.05 against a PRBS of 0.6).
  EXPECT_LE(warned, 2 * kAxes / 3) << "axes whose estimate is said to be biased";
}

TEST(TwoMassIdentification, TheModelsCountsAndFrequencyResponseFollowTheMeasured) {
  const Axis a{0.3, 0.12, 12.0, 0.08, 0.0};
  const ExperimentRecord r = experiment(a);
  const TwoMassIdentification id = identify_two_mass(known_drive(), r);
  ASSERT_EQ(id.model_motor_counts.size(), r.size());
  ASSERT_EQ(id.model_load_counts.size(), r.size());
  double squares = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    squares += std::pow(id.model_motor_counts[k] - static_cast<double>(r.motor[k]), 2) +
               std::pow(id.model_load_counts[k] - static_cast<double>(r.load[k]), 2);
  }
  EXPECT_NEAR(std::sqrt(squares / (2.0 * static_cast<double>(r.size()))), id.rms_residual, 0.05);
  // The response near the resonance: measured and model within 3 dB and 20 degrees.
  ASSERT_FALSE(id.motor_response.empty());
  const double f_0 = id.estimate.omega_0 / (2.0 * std::numbers::pi);
  int compared = 0;
  for (const auto& responses : {id.motor_response, id.load_response}) {
    for (const FrequencyPoint& p : responses) {
      if (p.f > 0.7 * f_0 && p.f < 1.3 * f_0) {
        EXPECT_NEAR(20.0 * std::log10(p.measured_magnitude / p.model_magnitude), 0.0, 3.0)
            << p.f << " Hz";
        EXPECT_NEAR(p.measured_phase, p.model_phase, 20.0) << p.f << " Hz";
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 4);
}

// A drive set for a two-mass axis controls the load; the experiment's centring loop still
// holds the motor (collocated with the current): on the load, this lightly damped axis
// (delta_0 0.01) rang out of its window before 3 s.
TEST(TwoMassIdentification, TheCentringHoldsALightlyDampedAxisOnItsMotorSide) {
  const Axis a{0.5832, 0.2689, 23.58, 0.0104, 0.0};
  const sil::SimulationResult r =
      run_experiment(a, testing::firmware_set(testing::two_mass_partial_spec()));
  EXPECT_TRUE(r.faults.empty()) << static_cast<int>(r.faults.front().code);
  EXPECT_EQ(record_of(r.identification, 2.5e-3).size(), 1200U);
}

// A record of 400 samples with the given counts; refused with a message holding `says`.
void expect_refused(const std::vector<std::int64_t>& motor, const std::vector<std::int64_t>& load,
                    const std::string& says) {
  ExperimentRecord r;
  r.T_E = 2.5e-3;
  r.w1.assign(motor.size(), 0.1);
  r.motor = motor;
  r.load = load;
  try {
    (void)identify_two_mass(known_drive(), r);
    FAIL() << "no error";
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(TwoMassIdentification, ARecordWithoutMotionTheLoadsOrATwistIsRefused) {
  std::vector<std::int64_t> moving;
  for (std::int64_t k = 0; k < 400; ++k) {
    moving.push_back(static_cast<std::int64_t>(40.0 * std::sin(0.05 * static_cast<double>(k))));
  }
  expect_refused(moving, std::vector<std::int64_t>(400, 0), "--kind rigid");
  expect_refused(std::vector<std::int64_t>(400, 3), moving, "raise the amplitude");
  expect_refused(moving, moving, "no twist to measure a resonance from");
}

// The oscillator's closed form against a fine Runge-Kutta integration of the same equation.
TwistOscillator::State integrated(double omega, double delta, TwistOscillator::State z,
                                  double start, double rise, double slope, double end, double T_E) {
  const int steps = 20000;
  const double h = T_E / steps;
  const auto input = [&](double t) { return t < rise ? start + slope * t : end; };
  const auto f = [&](double t, const TwistOscillator::State& x) {
    return TwistOscillator::State(x(1),
                                  input(t) - omega * omega * x(0) - 2.0 * delta * omega * x(1));
  };
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    const auto k1 = f(t, z), k2 = f(t + h / 2, z + h / 2 * k1), k3 = f(t + h / 2, z + h / 2 * k2),
               k4 = f(t + h, z + h * k3);
    z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return z;
}

TEST(TwistOscillator, IsTheExactResponseToARampThenAHold) {
  const double T_E = 2.5e-3;
  for (const double delta : {0.02, 0.4, 1.0, 1.7}) {
    const TwistOscillator o(600.0, delta, T_E);
    const TwistOscillator::State z(1e-3, -0.2);
    for (const double rise : {0.0, 4e-4, T_E}) {
      const double slope = rise > 0.0 ? 900.0 : 0.0;
      const double end = 0.3 + slope * rise;
      const auto exact = o.ramp_then_hold(z, 0.3, rise, slope, end);
      const auto reference = integrated(600.0, delta, z, 0.3, rise, slope, end, T_E);
      EXPECT_NEAR(exact(0), reference(0), 1e-9 * (1.0 + std::abs(reference(0))))
          << delta << " " << rise;
      EXPECT_NEAR(exact(1), reference(1), 1e-7 * (1.0 + std::abs(reference(1))))
          << delta << " " << rise;
    }
  }
}

TEST(FrequencyResponse, ADelayOfOneSampleHasUnitGainAndALinearPhase) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  std::vector<double> input(1200), delayed(1200, 0.0);
  for (std::size_t k = 0; k < input.size(); ++k) {
    input[k] = noise(rng);
    delayed[k] = k > 0 ? input[k - 1] : 0.0;
  }
  const double T_E = 2.5e-3;
  const std::vector<FrequencyPoint> h = compare_responses(input, delayed, input, T_E);
  ASSERT_EQ(h.size(), 128U);
  EXPECT_NEAR(h.front().f, 1.0 / (256 * T_E), 1e-9);
  for (const FrequencyPoint& p : h) {
    EXPECT_NEAR(p.measured_magnitude, 1.0, 0.05) << p.f;
    EXPECT_NEAR(p.measured_phase, -360.0 * p.f * T_E, 3.0) << p.f;
    EXPECT_NEAR(p.model_magnitude, 1.0, 1e-9);
    EXPECT_NEAR(p.model_phase, 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace slimo::identification
