// A fixed-rate trace (TraceRecording::rate): rows at exactly k / rate, the exact state there,
// the event rows only when asked for, and metrics that do not depend on the trace.
#include <cmath>

#include <gtest/gtest.h>

#include "sil/hybrid_simulation.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo {
namespace {

// The bench move of fig. 5.34, shortened to the move and the first of the rest.
sil::HybridSetup bench(double rate, bool events) {
  sil::HybridSetup s;
  s.plant = *plant_models::preset("rigid");
  s.parameters = testing::firmware_set(testing::bench_spec());
  s.setpoints = {{0.0, 25.0}};
  s.duration = 0.5;
  s.recording.keep_trace = true;
  s.recording.rate = rate;
  s.recording.events = events;
  return s;
}

TEST(TraceRate, RowsAtExactlyKOverTheRateAndNothingElse) {
  const double rate = 800.0;
  const auto r = sil::run_hybrid(bench(rate, false));
  ASSERT_EQ(r.trace.size(), 401U);  // 0, 1/800, ..., 0.5
  for (std::size_t k = 0; k < r.trace.size(); ++k) {
    EXPECT_EQ(r.trace[k].t, static_cast<double>(k) / rate) << k;
  }
}

TEST(TraceRate, TheRowsAreTheTrajectoryTheEventTraceFollows) {
  const auto every_event = sil::run_hybrid(bench(0.0, false));
  const auto sampled = sil::run_hybrid(bench(1000.0, false));
  // An event row at or just before each instant: theta moves by less than n dt in between.
  std::size_t e = 0;
  for (const auto& row : sampled.trace) {
    while (e + 1 < every_event.trace.size() && every_event.trace[e + 1].t <= row.t) {
      ++e;
    }
    const auto& before = every_event.trace[e];
    const double dt = row.t - before.t;
    EXPECT_LE(std::abs(row.theta - before.theta), 1.2 * dt / 6.316e-3 + 1e-9) << row.t;
    EXPECT_EQ(row.reference, before.reference) << row.t;
  }
}

TEST(TraceRate, EventRowsOnlyWhenAskedAndMetricsIndependentOfTheTrace) {
  const auto plain = sil::run_hybrid(bench(0.0, false));
  const auto rate_only = sil::run_hybrid(bench(1000.0, false));
  const auto with_events = sil::run_hybrid(bench(1000.0, true));
  EXPECT_EQ(rate_only.trace.size(), 501U);
  // Every event's row and every instant's (an instant splits the interval it falls in).
  EXPECT_GE(with_events.trace.size(), plain.trace.size() + 501U);
  for (const auto* r : {&rate_only, &with_events}) {
    EXPECT_EQ(r->switching_times.size(), plain.switching_times.size());
    EXPECT_NEAR(*r->metrics.rise_time_s, *plain.metrics.rise_time_s, 1e-9);
    EXPECT_NEAR(*r->metrics.settling_time_s, *plain.metrics.settling_time_s, 1e-9);
    EXPECT_NEAR(*r->metrics.overshoot_pct, *plain.metrics.overshoot_pct, 1e-7);
    EXPECT_NEAR(r->metrics.peak_current, plain.metrics.peak_current, 1e-9);
    EXPECT_EQ(r->metrics.max_switching_hz, plain.metrics.max_switching_hz);
  }
}

}  // namespace
}  // namespace slimo
