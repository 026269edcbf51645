// The SIL's speed (Google Benchmark): simulated seconds per wall-clock second for the bench
// move of fig. 5.34 (theta_c = 25, six segments, T_E = 2.5 ms, Delta_sh = 0.1: about 3 kHz
// switching) in hybrid-real, hybrid-ideal and hybrid-pwm, with the digital current loop at
// 40 kHz, and the two-mass axis with friction in hybrid-real; trace recording included.
#include <benchmark/benchmark.h>

#include "sil/can_sil.hpp"
#include "sil/hybrid_simulation.hpp"
#include "tests/support/firmware_sets.hpp"

namespace {

using Runner = slimo::sil::SimulationResult (*)(const slimo::sil::HybridSetup&);

slimo::sil::SimulationResult direct(const slimo::sil::HybridSetup& s) {
  return slimo::sil::run_hybrid(s);
}
slimo::sil::SimulationResult over_inproc_bus(const slimo::sil::HybridSetup& s) {
  return slimo::sil::run_hybrid_on_bus(s, {});
}

void measure(benchmark::State& state, const slimo::sil::HybridSetup& setup,
             Runner runner = direct) {
  double simulated = 0.0;
  for (auto _ : state) {
    const auto r = runner(setup);
    simulated += r.metrics.sim_seconds;
    benchmark::DoNotOptimize(r.metrics.final_error);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

// The bench move of fig. 5.34 with the given analog loop.
slimo::sil::HybridSetup bench_move(slimo::sil::CurrentLoopKind kind) {
  auto spec = slimo::testing::bench_spec();
  spec.speed_limit = slimo::design::SpeedLimitMode::Segments;
  slimo::sil::HybridSetup setup;
  setup.plant = *slimo::plant_models::preset("rigid");
  setup.parameters = slimo::testing::firmware_set(spec);
  setup.setpoints = {{0.0, 25.0}};
  setup.loop.kind = kind;
  setup.duration = 0.8;
  return setup;
}

void run(benchmark::State& state, slimo::sil::CurrentLoopKind kind) {
  measure(state, bench_move(kind));
}

void BM_Sil_HybridReal(benchmark::State& s) {
  run(s, slimo::sil::CurrentLoopKind::Real);
}
void BM_Sil_HybridIdeal(benchmark::State& s) {
  run(s, slimo::sil::CurrentLoopKind::Ideal);
}
void BM_Sil_HybridPwm(benchmark::State& s) {
  run(s, slimo::sil::CurrentLoopKind::Pwm);
}
// The digital loop at its default 40 kHz: every sample a time event.
void BM_Sil_HybridDigital40k(benchmark::State& s) {
  run(s, slimo::sil::CurrentLoopKind::Digital);
}

// The two-mass axis of 6.6 under the partial structure (6.12.2), hybrid-real, with dry
// friction on the load (stiction 0.1, Coulomb 0.08): a 0.05 step, then sticking and slipping.
void BM_Sil_TwoMassHybridRealWithFriction(benchmark::State& state) {
  slimo::sil::HybridSetup setup;
  setup.plant = *slimo::plant_models::preset("two-mass");
  setup.parameters = slimo::testing::firmware_set(slimo::testing::two_mass_partial_spec());
  setup.friction = {0.0, 0.08, 0.1};
  setup.setpoints = {{0.0, 0.05}};
  setup.loop.kind = slimo::sil::CurrentLoopKind::Real;
  setup.duration = 1.0;
  measure(state, setup);
}

// The bench move with the plant and the controller exchanging the SIL bridge frames on the
// in-process CAN bus (what `slimo sil` runs by default).
void BM_Sil_HybridRealOverInprocBus(benchmark::State& state) {
  measure(state, bench_move(slimo::sil::CurrentLoopKind::Real), over_inproc_bus);
}

BENCHMARK(BM_Sil_HybridReal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sil_HybridRealOverInprocBus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sil_TwoMassHybridRealWithFriction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sil_HybridIdeal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sil_HybridPwm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sil_HybridDigital40k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
