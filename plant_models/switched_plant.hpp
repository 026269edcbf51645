// A motor-drive plant as a piecewise-affine system for the SIL: linear between events, with
// changes of structure when a body sticks or breaks loose (dry friction with stiction).
// The rigid drive (5.47-5.49) and the two-mass axis (6.48-6.50, 6.83) implement it.
#pragma once

#include <memory>
#include <vector>

#include "plant_models/dry_friction.hpp"
#include "plant_models/exact_propagation.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::plant_models {

// What the encoders and speed sensors of the drive see (rigid: motor = load).
struct SensedMotion {
  double theta_M = 0.0, theta_L = 0.0;
  double n_M = 0.0, n_L = 0.0;
};

class SwitchedPlant {
 public:
  static constexpr int kI = 0;  // the armature current is state 0 of every plant

  SwitchedPlant(const SwitchedPlant&) = delete;
  SwitchedPlant& operator=(const SwitchedPlant&) = delete;
  virtual ~SwitchedPlant() = default;

  [[nodiscard]] const StateVector& state() const { return x_; }
  StateVector& state() { return x_; }
  [[nodiscard]] const PlantParameters& parameters() const { return p_; }

  // The dynamics under a constant bridge voltage u and resistant torque m_r (on the load).
  [[nodiscard]] virtual AffineDynamics dynamics(double u, double m_r) const = 0;
  // di/dt = ... + u / (r_a T_a) (5.47, 6.50): the bridge voltage enters the current only.
  [[nodiscard]] double current_input_gain() const { return 1.0 / (p_.r_a * p_.T_a); }
  [[nodiscard]] virtual SensedMotion motion() const = 0;
  // m_t (6.48f); 0 for the rigid drive.
  [[nodiscard]] virtual double transmitted_torque() const { return 0.0; }

  // Friction events of every body, ids from first_id (DryFriction::kEventsPerBody each).
  void friction_events(double m_r, int first_id, std::vector<LinearEvent>& out) const;
  // Applies friction event `which` (relative to first_id) at the present state.
  void on_friction_event(int which, double m_r);
  // Decides every body's friction structure at the present state (start, torque steps).
  void settle_friction(double m_r);
  // Which bodies are stuck, one bit each: the plant's structure (kept as the bodies change:
  // a run reads it at every event).
  [[nodiscard]] int structure() const { return structure_; }
  [[nodiscard]] bool load_stuck() const { return bodies_[load_body_].stuck(); }
  // Changes of the load between stuck and moving since the start.
  [[nodiscard]] int load_stick_slip_transitions() const { return load_transitions_; }

 protected:
  SwitchedPlant(const PlantParameters& p, int states);
  // Decides every body's friction structure at rest (the constructors, after add_body).
  void start_at_rest();
  // Adds a body with friction whose speed is state speed_index; the first is the load.
  void add_body(const Friction& f, int speed_index);
  [[nodiscard]] const DryFriction& body(int k) const { return bodies_[k]; }
  // Zero dynamics but for the armature circuit, the same for every plant (5.47, 6.50):
  //   di/dt = -i/T_a - phi n_M/(r_a T_a) + u/(r_a T_a), n_M the state speed_M.
  [[nodiscard]] AffineDynamics armature_dynamics(double u, int speed_M) const;
  // The torque driving body k, its own friction excluded.
  [[nodiscard]] virtual DrivingTorque driving_torque(int k, double m_r) const = 0;

  PlantParameters p_;
  StateVector x_;

 private:
  // After a body's friction was decided: the transition count and the structure.
  void note_bodies(bool was_stuck);
  std::vector<DryFriction> bodies_;
  int structure_ = 0;
  int load_body_ = 0;
  int load_transitions_ = 0;
};

// The SIL plant of p's kind: rigid (friction on the motor) or two-mass (load_friction on the
// load, motor_friction on the motor side). Throws std::invalid_argument for other kinds.
[[nodiscard]] std::unique_ptr<SwitchedPlant> make_switched_plant(const PlantParameters& p,
                                                                 const Friction& load_friction,
                                                                 const Friction& motor_friction);

}  // namespace slimo::plant_models
