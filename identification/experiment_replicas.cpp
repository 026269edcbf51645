#include "identification/experiment_replicas.hpp"

#include <cmath>
#include <stdexcept>

#include "sil/hybrid_simulation.hpp"

namespace slimo::identification {

namespace {

// The inertias of the replicas span the estimate +-1 %: the bias moves with the axis' fine
// motion over far less (a 0.2 % change of T_m already redraws it), so the cloud samples it.
constexpr double kInertiaSpread = 0.01;

// Fractional parts of multiples of these fill [0, 1) evenly and unlike one another (the
// golden ratio's, and the plastic number's): the load's phase and the inertia's scale.
constexpr double kGolden = 0.6180339887498949, kPlastic = 0.7548776662466927;

double fraction(double x) {
  return x - std::floor(x);
}

}  // namespace

std::vector<Replica> experiment_replicas(const KnownDrive& drive, const ReplicaAxis& axis,
                                         const firmware::IdentificationSet& experiment, int count) {
  sil::HybridSetup s;
  s.friction = axis.friction;
  s.motor_friction = axis.motor_friction;
  if (axis.resistant_torque != 0.0) {
    s.resistant_torque = {{0.0, axis.resistant_torque}};
  }
  s.parameters = drive.parameters;
  s.identification = experiment;
  s.current_sense = drive.current_sense;  // the replicas measure what the drive measured
  s.loop.delta_sh = axis.plant.delta_sh;  // the drive's analog loop (5.6)
  s.loop.u_max = axis.plant.u_max;
  s.loop.u_min = axis.plant.u_min();
  const double T_E = static_cast<double>(drive.parameters.T_E);
  s.duration = static_cast<double>(experiment.duration) + 2.0 * T_E;  // as the drive ran it
  std::vector<Replica> out;
  for (int k = 0; k < count; ++k) {
    Replica r{axis, {}};
    const double scale = 1.0 + kInertiaSpread * (2.0 * fraction(0.5 + k * kPlastic) - 1.0);
    r.axis.plant.T_m *= scale;
    r.axis.plant.T_M *= scale;
    r.axis.plant.T_L *= scale;
    s.plant = r.axis.plant;
    s.motor_encoder_phase = (k + 0.5) / count;
    s.load_encoder_phase = fraction(0.5 + k * kGolden);
    const sil::SimulationResult run = sil::run_hybrid(s);
    if (!run.faults.empty() || run.abort_time) {
      continue;
    }
    try {
      r.record = record_of(run.identification, T_E);
    } catch (const std::invalid_argument&) {  // too short to fit
      continue;
    }
    out.push_back(std::move(r));
  }
  return out;
}

double replica_half_width(const std::vector<double>& errors) {
  if (errors.size() < 2) {
    return 0.0;
  }
  double squares = 0.0;
  for (const double e : errors) {
    squares += e * e;
  }
  return 1.96 * std::sqrt(squares / static_cast<double>(errors.size()));
}

}  // namespace slimo::identification
