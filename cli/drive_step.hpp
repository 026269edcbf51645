// The commissioning's verification step on a drive's own axis (`slimo commission --bus B`
// without --sil): the designed set downloaded, the drive enabled, its telemetry at every step,
// theta_c = theta_0 + step commanded (theta_0: where the axis stands) and held; the step's
// figures from the positions the drive reports, by the metrics a SIL run computes
// (sil/metrics.hpp), its rows at k T_E after the step. The drive is left disabled, its
// telemetry off.
#pragma once

#include <functional>
#include <string>

#include "firmware/parameter_set.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::cli {

struct DriveStepRequest {
  std::string bus, candump;
  int node = 1;
  firmware::ParameterSet set{};
  double N_cap = 1440.0;  // the encoder's counts per unit (the in-position band)
  double step = 0.0;      // per-unit, from where the axis stands
  double duration = 0.0;  // s after the step
};

// The step's result: its metrics, the faults the drive's heartbeats latched, the final state.
// Each row (t from the step, theta from theta_0) goes to on_row too. Throws ExperimentFailed
// when the link fails or the drive falls silent, std::runtime_error when it refuses the set.
[[nodiscard]] sil::SimulationResult drive_step(
    const DriveStepRequest& r, const std::function<void(const sil::TraceRow&)>& on_row);

}  // namespace slimo::cli
