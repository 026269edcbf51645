// Cost of one T_E control step on the host (Google Benchmark): the whole step of
// DriveController<HostHal> (measurement, supervisor, limiter chain, integrator correction,
// DAC write), for the bench's position-integrator structure and the two-mass partial one.
#include <benchmark/benchmark.h>

#include "firmware/drive_controller.hpp"
#include "hal/host/host_hal.hpp"
#include "tests/support/firmware_sets.hpp"

namespace {

using slimo::firmware::DriveController;
using slimo::hal::host::HostHal;

void run_steps(benchmark::State& state, const slimo::firmware::ParameterSet& p) {
  HostHal hal;
  DriveController<HostHal> drive(hal);
  if (drive.load_parameters(p).status != slimo::firmware::CommandStatus::Accepted ||
      drive.enable() != slimo::firmware::CommandStatus::Accepted) {
    state.SkipWithError("parameter set rejected");
    return;
  }
  (void)drive.set_setpoint(0.5F);
  std::uint32_t k = 0;
  for (auto _ : state) {
    hal.motor.counts += (++k % 3U);
    hal.load.counts += (k % 2U);
    drive.step();
    benchmark::DoNotOptimize(hal.dac.code);
  }
}

void BM_ControlStep_PositionIntegrator(benchmark::State& state) {
  auto spec = slimo::testing::bench_spec();
  spec.speed_limit = slimo::design::SpeedLimitMode::Segments;  // six segments, fig. 5.34
  spec.speed_source = slimo::firmware::SpeedSource::Difference;
  run_steps(state, slimo::testing::firmware_set(spec));
}

void BM_ControlStep_PositionIntegratorObserver(benchmark::State& state) {
  auto spec = slimo::testing::bench_spec();
  spec.speed_limit = slimo::design::SpeedLimitMode::Segments;
  spec.speed_source = slimo::firmware::SpeedSource::Observer;
  run_steps(state, slimo::testing::firmware_set(spec));
}

void BM_ControlStep_TwoMassPartial(benchmark::State& state) {
  run_steps(state, slimo::testing::firmware_set(slimo::testing::two_mass_partial_spec()));
}

BENCHMARK(BM_ControlStep_PositionIntegrator);
BENCHMARK(BM_ControlStep_PositionIntegratorObserver);
BENCHMARK(BM_ControlStep_TwoMassPartial);

}  // namespace
