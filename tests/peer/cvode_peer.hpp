// An independent reference for the SIL (issue 15): what sil::run_hybrid simulates in
// hybrid-real, integrated by SUNDIALS CVODE (Adams, root finding on every switching and
// change of structure), sharing none of slimo's propagation. The plant's right-hand side
// (5.47-5.49; 6.46-6.50 with m_t from 6.48f), the hysteresis comparator and bridge (5.6),
// the DAC, its delay and the encoders (5.16) and the dry friction with stiction (6.9) are
// written here from the thesis. The controller is the real firmware, called through
// sil::direct_link as the SIL calls it.
#pragma once

#include <cstdint>
#include <vector>

#include "sil/hybrid_simulation.hpp"

namespace slimo::testing::cvode_peer {

// What the plant gave the controller at a sampling instant k T_E.
struct Sample {
  double t = 0.0;
  double theta = 0.0;        // the controlled position: rigid theta, two-mass theta_L
  std::uint32_t counts = 0;  // its encoder reading
};

struct Tolerances {
  double rtol = 1e-10;
  // Per-unit states are of order 1: rtol times that. Tighter costs steps without changing
  // the agreement; 1e-8 loses the current near 0 (errors of 2e-4 in theta).
  double atol = 1e-10;
};

struct Result {
  std::vector<Sample> samples;
  std::vector<double> switching_times;  // every change of the bridge voltage, enable included
  int load_stick_slip_transitions = 0;
  double sim_seconds = 0.0;
  long steps = 0, rhs_evaluations = 0, reinitialisations = 0;  // CVODE's work
};

// Runs a hybrid-real setup. Throws std::invalid_argument for what the peer does not model
// (another current loop, a link other than the direct one, friction on the two-mass motor).
[[nodiscard]] Result run(const sil::HybridSetup& setup, const Tolerances& tolerances = {});

// The suite's cases, the setups of tests/benchmarks/sil_benchmark.cpp: the bench move of
// fig. 5.34 (BM_Sil_HybridReal) and the two-mass axis, partial structure, with dry friction
// on the load (BM_Sil_TwoMassHybridRealWithFriction).
[[nodiscard]] sil::HybridSetup bench_move();
[[nodiscard]] sil::HybridSetup two_mass_with_friction();

}  // namespace slimo::testing::cvode_peer
