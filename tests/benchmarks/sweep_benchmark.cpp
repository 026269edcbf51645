// Sweep throughput (Google Benchmark): grid points per second of `slimo sweep` for the
// T_L locus of fig. 6.12 on a ten times finer grid (T_L = 6 ... 24 ms by 0.01 ms, 1801 points;
// two-mass-complete, rho = 148, T_E = 2.5 ms, seven poles a point):
// each point discretizes the loop (ZOH) and computes its eigenvalues. One thread gives the
// figure per core; the second benchmark uses every core.
#include <benchmark/benchmark.h>

#include "design/sensitivity_sweep.hpp"
#include "tests/support/designs.hpp"

namespace {

void run(benchmark::State& state, unsigned jobs) {
  const auto d =
      slimo::testing::make_design({.plant = "two-mass",
                                   .structure = slimo::design::Structure::TwoMassComplete,
                                   .poles = slimo::testing::aligned5(148)});
  const auto sweep = slimo::design::make_sensitivity_sweep(
      d, {slimo::design::make_grid_axis("--vary", "T_L", 0.006, 0.024, 0.00001), std::nullopt});
  const std::size_t points = sweep.grid.size();
  for (auto _ : state) {
    double sum = 0.0;
    slimo::design::run_sweep(
        sweep, {0, points}, jobs,
        [&](std::size_t, const slimo::design::Roots& poles) { sum += poles.front().real(); });
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
}

void BM_Sweep_OneThread(benchmark::State& s) {
  run(s, 1);
}
void BM_Sweep_AllCores(benchmark::State& s) {
  run(s, 0);
}

BENCHMARK(BM_Sweep_OneThread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep_AllCores)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
