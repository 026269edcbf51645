// The verdict of a run: the metrics computed row by row against the commanded set points,
// empty when not reached; the faults the drive latched; a RunAborted turned into an outcome.
#include <algorithm>
#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "plant_models/plant_parameters.hpp"
#include "sil/can_sil.hpp"
#include "sil/hybrid_simulation.hpp"
#include "sil/metrics.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo {
namespace {

using sil::MetricsAccumulator;
using sil::MetricsSetup;
using sil::TraceRow;

constexpr double kCounts = 1440.0;  // per unit of position

MetricsSetup position_step(double target, double duration) {
  MetricsSetup s;
  s.setpoints = {{0.0, target}};
  s.counts_per_unit = kCounts;
  s.current_limit = 1.25;
  s.duration = duration;
  return s;
}

// theta(t) sampled every dt from 0 to `end`; `reference` is the controller's, not used.
sil::Metrics run_rows(const MetricsSetup& s, double end, double dt, double (*theta)(double)) {
  MetricsAccumulator m(s);
  for (double t = 0.0; t <= end + 1e-12; t += dt) {
    TraceRow row;
    row.t = t;
    row.theta = theta(t);
    row.reference = 8.0;  // frozen, as at a fault: the metrics must not follow it
    m.add(row);
  }
  return m.finish(end);
}

TEST(VerdictMetrics, AMoveThatStopsHalfWayReachesNothingButWhatHappened) {
  const auto m = run_rows(position_step(10.0, 1.0), 1.0, 1e-3,
                          [](double t) { return std::min(5.0, 50.0 * t); });
  EXPECT_FALSE(m.rise_time_s);
  EXPECT_FALSE(m.overshoot_pct);
  EXPECT_FALSE(m.settling_time_s);
  EXPECT_FALSE(m.in_position_time_s);
  EXPECT_NEAR(m.final_error, 5.0, 1e-12);  // to the set point, not to the frozen reference
  ASSERT_TRUE(m.final_error_rms);
  EXPECT_NEAR(*m.final_error_rms, 5.0, 1e-9);
}

// A first-order-like overshoot: up to 1.1 of the step at 0.2 s, back to the set point by 0.4 s.
double overshooting(double t) {
  return t < 0.2 ? 5.5 * t : t < 0.4 ? 1.1 - 0.5 * (t - 0.2) : 1.0;
}

TEST(VerdictMetrics, OvershootRiseAndSettlingOfACrossingResponse) {
  const auto m = run_rows(position_step(1.0, 0.6), 0.6, 1e-4, overshooting);
  ASSERT_TRUE(m.overshoot_pct);
  EXPECT_NEAR(*m.overshoot_pct, 10.0, 0.01);
  ASSERT_TRUE(m.rise_time_s);
  EXPECT_NEAR(*m.rise_time_s, 1.0 / 5.5, 1e-4);  // to the crossing: it overshoots
  ASSERT_TRUE(m.settling_time_s);                // 1.1 - 0.5 (t - 0.2) <= 1.02 from t = 0.36
  EXPECT_NEAR(*m.settling_time_s, 0.36, 2e-4);
}

TEST(VerdictMetrics, SettlingNeedsTheBandHeldForTheHoldTime) {
  // The run ends kHoldTime / 2 after the entry into the 2 % band: not settled yet.
  const double end = 0.36 + sil::kHoldTime / 2.0;
  EXPECT_FALSE(run_rows(position_step(1.0, end), end, 1e-4, overshooting).settling_time_s);
  const double later = 0.36 + 2.0 * sil::kHoldTime;
  EXPECT_TRUE(run_rows(position_step(1.0, later), later, 1e-4, overshooting).settling_time_s);
}

TEST(VerdictMetrics, InPositionIsOnTheEncoderReadingAndDoesNotMoveWithTheRunsLength) {
  // At rest half a count below the set point: the encoder floors it to one count away.
  auto half_count_below = [](double t) { return std::min(1.0, 4.0 * t) - 0.5 / kCounts; };
  std::optional<double> first;
  for (const double end : {0.4, 0.9, 3.0}) {
    auto s = position_step(1.0, end);
    const auto m = run_rows(s, end, 1e-4, half_count_below);
    ASSERT_TRUE(m.in_position_time_s) << end;
    EXPECT_NEAR(*m.in_position_time_s, 0.25, 2e-4) << end;  // the reading is 1 count from 0.25
    first = first.value_or(*m.in_position_time_s);
    EXPECT_EQ(*m.in_position_time_s, *first) << end;
    s.in_position_band = 0.5;  // tighter than the floor's one count: never in position
    EXPECT_FALSE(run_rows(s, end, 1e-4, half_count_below).in_position_time_s) << end;
  }
}

TEST(VerdictMetrics, InPositionIsForGoodAnExcursionAfterTheFirstEntryCounts) {
  // In position from 0.25 s, out by three counts from 0.5 to 0.6 s, back after.
  auto with_excursion = [](double t) {
    return std::min(1.0, 4.0 * t) - (t >= 0.5 && t < 0.6 ? 3.0 / kCounts : 0.0);
  };
  const auto m = run_rows(position_step(1.0, 1.0), 1.0, 1e-4, with_excursion);
  ASSERT_TRUE(m.in_position_time_s);
  EXPECT_NEAR(*m.in_position_time_s, 0.6, 2e-4);
  // A run that ends in the excursion is not in position.
  EXPECT_FALSE(run_rows(position_step(1.0, 0.55), 0.55, 1e-4, with_excursion).in_position_time_s);
}

TEST(VerdictMetrics, SwitchingFrequencyOverOneMillisecondWindows) {
  MetricsAccumulator m(position_step(1.0, 0.01));
  for (int k = 0; k < 100; ++k) {
    m.add_switching(k * 1e-4);  // a transition every 0.1 ms: 5 kHz
  }
  EXPECT_NEAR(m.finish(0.01).max_switching_hz, 5000.0, 1e-6);
}

// A stretch that wraps the window's ring at its first size (64 transitions), a burst that
// grows it to hold 300 (each growth from a wrapped ring), a quiet gap, then a lighter burst:
// the window keeps its transitions oldest first through each growth and counts what a
// direct count does.
TEST(VerdictMetrics, SwitchingFrequencyOfBurstsIsTheDirectCount) {
  std::vector<double> times;
  double t = 0.0;
  for (const auto& [count, per_window, quiet] :
       {std::tuple{100, 40.0, 0.0}, std::tuple{1000, 300.0, 3e-3}, std::tuple{400, 150.0, 0.0}}) {
    for (int k = 0; k < count; ++k) {
      times.push_back(t += 1e-3 / per_window);
    }
    t += quiet;
  }
  MetricsAccumulator m(position_step(1.0, t));
  std::size_t direct = 0;  // the most transitions within 1 ms before and at one of them
  for (std::size_t j = 0; j < times.size(); ++j) {
    m.add_switching(times[j]);
    std::size_t in = 0;
    for (std::size_t k = 0; k <= j; ++k) {
      in += times[j] - times[k] <= 1e-3 ? 1 : 0;
    }
    direct = std::max(direct, in - 1);
  }
  EXPECT_EQ(direct, 299U);  // the burst of 300 a window
  EXPECT_EQ(m.finish(t).max_switching_hz, static_cast<double>(direct) / 2.0 / 1e-3);
}

// The bench (5.7.12.3) with a 50 ms command watchdog: the set point is given once, so the
// drive stops and latches fault 5.
sil::HybridSetup watchdog_bench(double command_timeout) {
  parameters::ParameterFile set = testing::host_set(testing::bench_spec());
  set.supervisor.command_timeout = command_timeout;
  sil::HybridSetup s;
  s.plant = *plant_models::preset("rigid");
  s.parameters = parameters::to_valid_firmware(set, "test");
  s.setpoints = {{0.0, 25.0}};
  s.duration = 0.5;
  return s;
}

TEST(Verdict, TheDirectAndTheBusRunReportTheSameFaultAtTheStepThatLatchedIt) {
  const sil::HybridSetup setup = watchdog_bench(0.05);
  const auto direct = sil::run_hybrid(setup);
  const auto bus = sil::run_hybrid_on_bus(setup, {});
  for (const auto* r : {&direct, &bus}) {
    EXPECT_EQ(sil::outcome_of(*r), sil::Outcome::Faulted);
    ASSERT_EQ(r->faults.size(), 1U);
    EXPECT_EQ(r->faults[0].code, firmware::FaultCode::CommandTimeout);
    EXPECT_EQ(r->final_state, firmware::DriveState::Fault);
    EXPECT_FALSE(r->metrics.settling_time_s);
    EXPECT_GT(r->metrics.final_error, 1.0);  // far from theta_c = 25
  }
  EXPECT_EQ(direct.faults[0].t, bus.faults[0].t);
  EXPECT_GT(direct.faults[0].t, static_cast<double>(setup.parameters.command_timeout));
}

// A link that aborts the run at its first step at or after `at`, as another node would.
class AbortingLink final : public sil::ControllerLink {
 public:
  AbortingLink(std::unique_ptr<sil::ControllerLink> inner, double at)
      : inner_(std::move(inner)), at_(at) {}
  sil::ControllerOutputs step(double t, const sil::SensorReadings& in) override {
    if (t >= at_) {
      throw sil::RunAborted(t, "another node answered");
    }
    return inner_->step(t, in);
  }

 private:
  std::unique_ptr<sil::ControllerLink> inner_;
  double at_ = 0.0;
};

TEST(Verdict, AnAbortedRunKeepsTheMetricsOfThePartThatRan) {
  sil::HybridSetup setup = watchdog_bench(0.0);
  setup.recording.keep_trace = true;
  setup.link = [](const sil::HybridSetup& s) {
    return std::make_unique<AbortingLink>(sil::direct_link(s), 0.1);
  };
  const auto r = sil::run_hybrid(setup);
  EXPECT_EQ(sil::outcome_of(r), sil::Outcome::Aborted);
  ASSERT_TRUE(r.abort_time);
  EXPECT_NEAR(*r.abort_time, 0.1, 0.0025);
  EXPECT_EQ(r.abort_reason, "another node answered");
  EXPECT_NEAR(r.metrics.sim_seconds, *r.abort_time, 1e-12);
  EXPECT_NEAR(r.metrics.final_error, 25.0 - r.trace.back().theta, 1e-12);
  EXPECT_GT(r.metrics.peak_speed, 0.0);     // it moved
  EXPECT_FALSE(r.metrics.final_error_rms);  // the last 20 % were never reached
  EXPECT_FALSE(r.metrics.settling_time_s);
}

}  // namespace
}  // namespace slimo
