// How far an identification's estimates can be from the axis, measured on replicas of its
// experiment. The counts say where the axis is to a count, and the drive's centring loop
// feeds those counts back into w_1: the quantization's error enters the input the fit takes
// as known, and biases it (a closed loop's errors in variables; 0.1-0.6 % of T_m on the bench
// encoder, 100 times less with an encoder 100 times finer). That bias changes with the axis'
// fine motion (where each count is crossed), so from axis to axis it acts as an error of its
// own, and the runs of one experiment, alike, share it: an interval from the spread between
// the runs (the jackknife's) does not see it, and held T_m's error on 67-72 % of random
// axes. The replicas see it: the identified axis, its parameters within +-1 % of the
// estimate, runs the same experiment again in the SIL (the drive's firmware, its analog loop,
// the encoders), each replica with its encoders started at another fraction of a count; the
// errors of the replicas' estimates against their own axes are the estimator's.
#pragma once

#include <vector>

#include "firmware/identification_set.hpp"
#include "identification/current_model.hpp"
#include "identification/experiment_record.hpp"
#include "plant_models/dry_friction.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::identification {

// An axis an experiment runs on.
struct ReplicaAxis {
  plant_models::PlantParameters plant;    // the known drive's, with the mechanics
  plant_models::Friction friction;        // on the load (rigid: on the motor)
  plant_models::Friction motor_friction;  // two-mass: on the motor side
  double resistant_torque = 0.0;          // constant, on the load
};

struct Replica {
  ReplicaAxis axis;  // what an identification of the record should find
  ExperimentRecord record;
};

// `count` replicas of `experiment` run by `drive` on `axis`: replica k with its inertias (T_m;
// T_M and T_L) scaled within +-1 % (a sequence that fills the range evenly), its motor encoder
// (k + 1/2) / count of a count ahead and its load encoder by another sequence, so that the two
// phases do not move together; deterministic. A replica whose experiment faults is left out.
[[nodiscard]] std::vector<Replica> experiment_replicas(
    const KnownDrive& drive, const ReplicaAxis& axis, const firmware::IdentificationSet& experiment,
    int count);

// The half-width of a 95 % interval from replicas' errors (estimate less its axis' value):
// 1.96 times their root mean square (bias and spread together); 0 with fewer than two.
[[nodiscard]] double replica_half_width(const std::vector<double>& errors);

}  // namespace slimo::identification
