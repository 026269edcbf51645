// slimo's SIL against its CVODE peer (tests/peer/cvode_peer.hpp) on the same setups, side by
// side in one run (--benchmark_filter=Peer): each reports sim_s_per_wall_s, and each slimo
// benchmark x_cvode, its speed over that of the CVODE benchmark of its case, run just before
// it (issue 15's target: >= 100). The peer agrees with slimo to 1e-6 in theta at every
// sample (tests/peer/cvode_peer_test.cpp) at the tolerances used here.
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>

#include "sil/hybrid_simulation.hpp"
#include "tests/peer/cvode_peer.hpp"

namespace {

namespace peer = slimo::testing::cvode_peer;

enum Case { kBench, kTwoMass };

slimo::sil::HybridSetup setup_of(Case c) {
  return c == kBench ? peer::bench_move() : peer::two_mass_with_friction();
}

// The CVODE peer's speed by case, once its benchmark has run.
std::array<double, 2> cvode_speed{};

// Runs `run` (returning the simulated seconds) in the benchmark loop; returns the simulated
// seconds per wall-clock second.
template <class Run>
double measure(benchmark::State& state, Run run) {
  double simulated = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    simulated += run();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  return simulated / wall;
}

void cvode(benchmark::State& state, Case c) {
  const auto setup = setup_of(c);
  peer::Result last;
  cvode_speed[c] = measure(state, [&] {
    last = peer::run(setup);
    return last.sim_seconds;
  });
  // CVODE's work per run: its steps and the restarts at every switching and sample.
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["restarts"] = static_cast<double>(last.reinitialisations);
}

void slimo_sil(benchmark::State& state, Case c) {
  const auto setup = setup_of(c);
  const double speed = measure(state, [&] {
    const auto r = slimo::sil::run_hybrid(setup);
    benchmark::DoNotOptimize(r.metrics.final_error);
    return r.metrics.sim_seconds;
  });
  if (cvode_speed[c] > 0.0) {
    state.counters["x_cvode"] = speed / cvode_speed[c];
  }
}

void BM_Peer_Cvode_HybridReal(benchmark::State& s) {
  cvode(s, kBench);
}
void BM_Peer_Slimo_HybridReal(benchmark::State& s) {
  slimo_sil(s, kBench);
}
void BM_Peer_Cvode_TwoMassHybridRealWithFriction(benchmark::State& s) {
  cvode(s, kTwoMass);
}
void BM_Peer_Slimo_TwoMassHybridRealWithFriction(benchmark::State& s) {
  slimo_sil(s, kTwoMass);
}

BENCHMARK(BM_Peer_Cvode_HybridReal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Peer_Slimo_HybridReal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Peer_Cvode_TwoMassHybridRealWithFriction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Peer_Slimo_TwoMassHybridRealWithFriction)->Unit(benchmark::kMillisecond);

}  // namespace
