// Replicas of an experiment (identification/experiment_replicas.hpp): the drive's own
// experiment run again on an axis, each replica's inertia within +-1 % and its encoders at
// another fraction of a count, so that their counts differ; and the half-width from their
// errors.
#include "identification/experiment_replicas.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "identification/rigid_identification.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::identification {
namespace {

TEST(ExperimentReplicas, EachRunsTheExperimentOnANearbyAxisWithItsEncodersElsewhereInACount) {
  KnownDrive d;
  d.plant = *plant_models::preset("rigid");
  d.parameters = testing::firmware_set(testing::bench_spec());
  ReplicaAxis axis;
  axis.plant = d.plant;
  axis.plant.T_m = 0.4;
  axis.friction = {0.0, 0.01, 0.01};
  const firmware::IdentificationSet experiment = rigid_experiment();
  const auto replicas = experiment_replicas(d, axis, experiment, 6);
  ASSERT_EQ(replicas.size(), 6U);
  const auto samples = static_cast<std::size_t>(std::lround(
      static_cast<double>(experiment.duration) / static_cast<double>(d.parameters.T_E)));
  std::set<double> inertias;
  std::set<std::vector<std::int64_t>> counts;
  for (const Replica& r : replicas) {
    EXPECT_LE(std::abs(r.axis.plant.T_m / 0.4 - 1.0), 0.01);
    EXPECT_EQ(r.axis.friction.coulomb, 0.01);
    EXPECT_GE(r.record.size(), samples);
    inertias.insert(r.axis.plant.T_m);
    counts.insert(r.record.motor);
    // Each replica is an experiment the fit identifies, near its own axis.
    const RigidIdentification id = identify_rigid(d, r.record);
    EXPECT_NEAR(id.estimate.T_m, r.axis.plant.T_m, 0.02 * r.axis.plant.T_m);
  }
  EXPECT_EQ(inertias.size(), 6U);
  EXPECT_EQ(counts.size(), 6U);
  // Deterministic: the same replicas again.
  const auto again = experiment_replicas(d, axis, experiment, 6);
  for (std::size_t k = 0; k < replicas.size(); ++k) {
    EXPECT_EQ(again[k].record.motor, replicas[k].record.motor);
  }
}

TEST(ExperimentReplicas, TheHalfWidthIsThe95PercentOfTheErrorsRootMeanSquare) {
  EXPECT_DOUBLE_EQ(replica_half_width({3.0, -4.0}), 1.96 * std::sqrt(12.5));  // bias counted
  EXPECT_DOUBLE_EQ(replica_half_width({2.0, 2.0}), 1.96 * 2.0);
  EXPECT_EQ(replica_half_width({1.0}), 0.0);
  EXPECT_EQ(replica_half_width({}), 0.0);
}

}  // namespace
}  // namespace slimo::identification
