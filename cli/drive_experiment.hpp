// The identification experiment run by a drive on its own axis, over a bus (`slimo identify
// --bus B` without --sil): the host downloads the parameter set (--params) or reads the one
// the drive holds, enables the drive, stages and starts the experiment, and records the
// samples the drive streams at every step until the experiment ends, the drive faults or it
// falls silent. The fit is the one of a recorded log.
#pragma once

#include "cli/identification_run.hpp"
#include "parameters/experiment_file.hpp"

namespace slimo::cli {

// Throws ExperimentFailed for an experiment the drive ended in a fault or did not finish,
// std::runtime_error for bad input (no valid set on the drive, an experiment it refuses).
[[nodiscard]] Experiment drive_experiment(const IdentifyOptions& o,
                                          const parameters::ExperimentFile& experiment);

}  // namespace slimo::cli
