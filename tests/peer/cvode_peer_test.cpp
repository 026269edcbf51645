// slimo's SIL (sil::run_hybrid, hybrid-real) against the independent CVODE peer
// (tests/peer/cvode_peer.hpp): the position at every sampling instant k T_E within 1e-6,
// the encoder readings the controller saw, and the bridge switchings one by one in number.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>

#include "tests/peer/cvode_peer.hpp"

namespace slimo::testing::cvode_peer {
namespace {

constexpr double kThetaTolerance = 1e-6;  // per-unit position (issue 15)

struct Comparison {
  std::size_t samples = 0;  // compared
  std::size_t missing = 0;  // peer samples with no slimo row at their instant
  double max_theta_error = 0.0;
  std::size_t count_differences = 0;  // encoder readings that differ
};

// The first slimo row at each of the peer's sampling instants (slimo lands on k T_E exactly).
Comparison compare(const sil::SimulationResult& slimo, const Result& peer, double N_cap) {
  Comparison c;
  std::size_t row = 0;
  for (const Sample& s : peer.samples) {
    while (row < slimo.trace.size() && slimo.trace[row].t < s.t) {
      ++row;
    }
    if (row == slimo.trace.size() || slimo.trace[row].t != s.t) {
      ++c.missing;
      continue;
    }
    const double theta = slimo.trace[row].theta;
    ++c.samples;
    c.max_theta_error = std::max(c.max_theta_error, std::abs(theta - s.theta));
    const auto counts =
        static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(theta * N_cap)));
    c.count_differences += counts != s.counts ? 1 : 0;
  }
  return c;
}

struct Runs {
  sil::SimulationResult slimo;
  Result peer;
  Comparison comparison;
};

Runs run_both(sil::HybridSetup setup, const sil::HybridSetup& peer_setup) {
  setup.recording.keep_trace = true;
  Runs r{sil::run_hybrid(setup), run(peer_setup), {}};
  r.comparison = compare(r.slimo, r.peer, setup.plant.N_cap);
  std::ostringstream figures;  // for the record (--gtest_output): the agreement reached
  figures << r.comparison.max_theta_error << " over " << r.comparison.samples << " samples, "
          << r.peer.switching_times.size() << " switchings (slimo "
          << r.slimo.switching_times.size() << "), " << r.peer.load_stick_slip_transitions
          << " stick/slip";
  ::testing::Test::RecordProperty("max_theta_error", figures.str());
  return r;
}

void expect_agreement(const Runs& r) {
  ASSERT_FALSE(r.slimo.abort_time) << r.slimo.abort_reason;
  EXPECT_GT(r.comparison.samples, 300U);
  EXPECT_EQ(r.comparison.missing, 0U);
  EXPECT_LT(r.comparison.max_theta_error, kThetaTolerance);
  EXPECT_EQ(r.comparison.count_differences, 0U);
  EXPECT_EQ(r.slimo.switching_times.size(), r.peer.switching_times.size());
}

TEST(CvodePeer, BenchMoveOfFig534AgreesAtEverySample) {
  const auto setup = bench_move();
  const Runs r = run_both(setup, setup);
  expect_agreement(r);
  EXPECT_GT(r.peer.switching_times.size(), 1000U);  // about 3 kHz over 0.8 s
}

TEST(CvodePeer, TwoMassWithDryFrictionAgreesAtEverySample) {
  const auto setup = two_mass_with_friction();
  const Runs r = run_both(setup, setup);
  expect_agreement(r);
  EXPECT_GT(r.peer.load_stick_slip_transitions, 0);
  EXPECT_EQ(r.slimo.metrics.load_stick_slip_transitions, r.peer.load_stick_slip_transitions);
}

// A computation delay of 0.3 ms between the sampling and the DAC (5.7.14.2): the bridge is
// enabled at the first sample, w_1 follows after the delay.
TEST(CvodePeer, BenchMoveWithAComputationDelayAgreesAtEverySample) {
  auto setup = bench_move();
  setup.delay = 0.3e-3;
  const Runs r = run_both(setup, setup);
  expect_agreement(r);
}

// The comparison can fail: the peer with a hysteresis 0.1 % wider is told apart.
TEST(CvodePeer, ComparisonSeesAHysteresisOnePerMilleWider) {
  const auto setup = bench_move();
  auto perturbed = setup;
  perturbed.loop.delta_sh *= 1.001;
  const Runs r = run_both(setup, perturbed);
  EXPECT_TRUE(r.comparison.max_theta_error >= kThetaTolerance ||
              r.slimo.switching_times.size() != r.peer.switching_times.size());
}

}  // namespace
}  // namespace slimo::testing::cvode_peer
