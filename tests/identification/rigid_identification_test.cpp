// The rigid mechanics identified from an experiment the drive runs in the SIL, which sees
// only what the drive sees (counts, its w_1), on plants drawn at random within the ranges of
// issue 17 (T_m 0.1-1 s, Coulomb 0-0.05, a resistant torque), with the real analog loop, dry
// friction with sticking and the encoder's quantization: T_m within 2 %, the Coulomb friction
// within 10 % of its value or 0.003.
#include "identification/rigid_identification.hpp"

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sil/hybrid_simulation.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::identification {
namespace {

struct Axis {
  double T_m = 0.278, viscous = 0.0, coulomb = 0.0, resistant = 0.0;
};

KnownDrive known_drive() {
  KnownDrive d;
  d.plant = *plant_models::preset("rigid");
  d.parameters = testing::firmware_set(testing::bench_spec());
  return d;
}

// The drive's experiment on the true axis: 3 s of current steps held near the start.
ExperimentRecord experiment(const KnownDrive& d, const Axis& a) {
  sil::HybridSetup s;
  s.plant = d.plant;
  s.plant.T_m = a.T_m;
  s.friction = {a.viscous, a.coulomb, a.coulomb};
  if (a.resistant != 0.0) {
    s.resistant_torque = {{0.0, a.resistant}};
  }
  s.parameters = d.parameters;
  s.duration = 3.05;
  s.identification = rigid_experiment();
  const sil::SimulationResult r = sil::run_hybrid(s);
  EXPECT_TRUE(r.faults.empty());
  return record_of(r.identification, static_cast<double>(d.parameters.T_E));
}

// The model's positions, where it has them, against the counts: the fitted runs' rms.
double model_rms(const ExperimentRecord& r, const RigidIdentification& id) {
  EXPECT_EQ(id.model_counts.size(), r.size());
  double squares = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (!std::isnan(id.model_counts[k])) {
      squares += std::pow(id.model_counts[k] - static_cast<double>(r.motor[k]), 2);
      ++n;
    }
  }
  EXPECT_EQ(n, id.samples_used);
  return std::sqrt(squares / static_cast<double>(n));
}

void expect_identified(const Axis& a, const ExperimentRecord& r) {
  const RigidIdentification id = identify_rigid(known_drive(), r);
  const std::string axis =
      fmt::format("T_m {}, coulomb {}, m_r {}: ", a.T_m, a.coulomb, a.resistant);
  EXPECT_NEAR(id.estimate.T_m, a.T_m, 0.02 * a.T_m)
      << axis << ::testing::PrintToString(id.warnings);
  EXPECT_NEAR(id.estimate.coulomb, a.coulomb, std::max(0.1 * a.coulomb, 0.003)) << axis;
  EXPECT_NEAR(id.estimate.resistant_torque, a.resistant, 0.003) << axis;
  // Each direction's dry friction: the load adds to one, takes from the other.
  EXPECT_NEAR(id.estimate.coulomb_forward, a.coulomb + a.resistant, 0.006) << axis;
  EXPECT_NEAR(id.estimate.coulomb_backward, a.coulomb - a.resistant, 0.006) << axis;
  EXPECT_GT(id.half_width.coulomb_forward, 0.0);
  EXPECT_NEAR(model_rms(r, id), id.rms_residual, 0.3) << axis;
  EXPECT_GT(id.half_width.T_m, 0.0);
  EXPECT_LT(id.half_width.T_m, 0.01 * a.T_m);
  EXPECT_LT(id.rms_residual, 0.5) << "counts: the fit is as good as the quantization";
}

TEST(RigidIdentification, TheBenchWithFrictionAndAResistantTorque) {
  const KnownDrive d = known_drive();
  const Axis a{0.278, 0.0, 0.02, 0.01};
  const ExperimentRecord r = experiment(d, a);
  expect_identified(a, r);
  const RigidIdentification id = identify_rigid(d, r);
  EXPECT_GE(id.runs_forward, 10);
  EXPECT_GE(id.runs_backward, 10);
  // Speeds that small do not tell a viscous term from the runs' starts: said, and left out.
  ASSERT_EQ(id.warnings.size(), 1U);
  EXPECT_NE(id.warnings[0].find("viscous friction is not determined"), std::string::npos);
  EXPECT_EQ(id.estimate.viscous, 0.0);
}

TEST(RigidIdentification, RandomAxesWithinTheStatedRanges) {
  const KnownDrive d = known_drive();
  std::mt19937 rng(1717);
  std::uniform_real_distribution<double> T_m(0.1, 1.0), coulomb(0.0, 0.05), m_r(-0.02, 0.02);
  for (int k = 0; k < 40; ++k) {
    const Axis a{T_m(rng), 0.0, coulomb(rng), m_r(rng)};
    expect_identified(a, experiment(d, a));
  }
}

// A record of 400 samples at rest but for `motor` counts; refused with a message holding `says`.
void expect_refused(const std::vector<std::int64_t>& motor, const std::string& says) {
  ExperimentRecord r;
  r.T_E = 2.5e-3;
  r.w1.assign(motor.size(), 0.1);
  r.motor = motor;
  r.load.assign(motor.size(), 0);
  try {
    (void)identify_rigid(known_drive(), r);
    FAIL() << "no error";
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(RigidIdentification, AnExperimentThatMovesOneWayOnlyIsRefused) {
  std::vector<std::int64_t> accelerating;
  for (std::int64_t k = 0; k < 400; ++k) {
    accelerating.push_back(k * k / 100);
  }
  expect_refused(accelerating, "0 backward");
}

TEST(RigidIdentification, AnExperimentThatBarelyMovesIsRefusedWithWhatToChange) {
  std::vector<std::int64_t> still(400, 0);
  still[200] = 5;
  expect_refused(still, "raise the amplitude");
}

TEST(ExperimentRecord, UnwrapsTheCountersAndRefusesAGap) {
  std::vector<std::pair<double, sil::IdentificationReading>> samples;
  for (std::uint32_t k = 0; k < 30; ++k) {  // through the 20-bit counter's wrap, downward
    const auto counts = static_cast<std::uint32_t>(3 - static_cast<std::int32_t>(k)) &
                        sil::kIdentificationCountsMask;
    samples.push_back(
        {k * 2.5e-3, {static_cast<std::uint8_t>(k + 250U), counts, 0, 0.1, std::nullopt}});
  }
  const ExperimentRecord r = record_of(samples, 2.5e-3);
  ASSERT_EQ(r.size(), 30U);
  EXPECT_EQ(r.motor.back(), -29);
  samples.erase(samples.begin() + 10);
  EXPECT_THROW((void)record_of(samples, 2.5e-3), std::invalid_argument);
  samples.resize(5);
  EXPECT_THROW((void)record_of(samples, 2.5e-3), std::invalid_argument);
}

// The measured current a sample carries is the mean over the interval before it: interval k's
// is sample k + 1's (the last interval holds the one before); a sample that lost it, once the
// others carry it, is refused.
TEST(ExperimentRecord, TheMeasuredCurrentIsEachIntervalsAndALostOneIsRefused) {
  std::vector<std::pair<double, sil::IdentificationReading>> samples;
  for (std::uint32_t k = 0; k < 30; ++k) {
    samples.push_back(
        {k * 2.5e-3, {static_cast<std::uint8_t>(k), 0, 0, 0.1, 0.001 * static_cast<double>(k)}});
  }
  samples[0].second.current.reset();  // the first sample's is from before the experiment
  const ExperimentRecord r = record_of(samples, 2.5e-3);
  ASSERT_EQ(r.current.size(), 30U);
  for (std::size_t k = 0; k + 1 < r.size(); ++k) {
    EXPECT_DOUBLE_EQ(r.current[k], 0.001 * static_cast<double>(k + 1)) << k;
  }
  EXPECT_DOUBLE_EQ(r.current.back(), r.current[28]);
  samples[12].second.current.reset();
  try {
    (void)record_of(samples, 2.5e-3);
    ADD_FAILURE() << "a lost current frame was not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sequence 12"), std::string::npos) << e.what();
  }
}

// The current a SIL board measures is the mean of the plant's current over each T_E: on a
// rigid axis without friction or load it is what moves the axis, T_m dn/dt = phi i (5.13), so
// phi mean T_E is T_m times the speed's change over the interval, to within the frame's
// resolution (0.0002 per-unit; the trapezoid of the passes is some 1e-4 of the mean at a step).
TEST(ExperimentRecord, TheSimulatedBoardsCurrentIsTheMeanThatMovesTheAxis) {
  const KnownDrive d = known_drive();
  sil::HybridSetup s;
  s.plant = d.plant;
  s.parameters = d.parameters;
  s.duration = 0.5;
  s.identification = rigid_experiment();
  s.current_sense = true;
  s.recording.keep_trace = true;
  const sil::SimulationResult run = sil::run_hybrid(s);
  ASSERT_TRUE(run.faults.empty());
  const double T_E = static_cast<double>(d.parameters.T_E);
  std::vector<double> speed;  // n at each sample, from the row the sample's DAC made
  for (const auto& row : run.trace) {
    const double k = std::round(row.t / T_E);
    if (row.t == k * T_E && speed.size() == static_cast<std::size_t>(k)) {
      speed.push_back(row.n);
    }
  }
  ASSERT_GT(run.identification.size(), 100U);
  int compared = 0;
  for (std::size_t k = 1; k < run.identification.size(); ++k) {
    const auto& [t, reading] = run.identification[k];
    const auto step = static_cast<std::size_t>(std::round(t / T_E));
    ASSERT_TRUE(reading.current.has_value()) << k;
    if (step < speed.size()) {
      EXPECT_NEAR(d.plant.phi * *reading.current * T_E,
                  d.plant.T_m * (speed[step] - speed[step - 1]), 2e-4 * T_E)
          << "at " << t;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

}  // namespace
}  // namespace slimo::identification
