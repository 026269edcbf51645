// The T_E control step of the drive, and the command interface the CAN layer calls.
//
// A template over the board's hardware context (hal::DriveHal), so that the same code runs on
// the Cortex-M4F and on the host HAL of the SIL. No heap, no exceptions, bounded loops.
//
// One step: read the encoders -> measure positions, speeds and m_t -> detect faults ->
// supervisor -> control law (control_law.hpp) -> write w_1 to the DAC -> time the step.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "firmware/control_law.hpp"
#include "firmware/identification_excitation.hpp"
#include "firmware/identification_set.hpp"
#include "firmware/measurement.hpp"
#include "firmware/parameter_set.hpp"
#include "firmware/parameter_validation.hpp"
#include "firmware/setpoint_queue.hpp"
#include "firmware/speed_observer.hpp"
#include "firmware/step_clock.hpp"
#include "firmware/step_timing.hpp"
#include "firmware/supervisor.hpp"
#include "hal/drive_hal.hpp"

namespace slimo::firmware {

// What the drive reports (heartbeat and telemetry).
struct Telemetry {
  StepCount step = 0;  // controller clock: steps since boot; 0 while no set is valid
  DriveState state = DriveState::Disabled;
  FaultCode fault = FaultCode::None;
  std::uint8_t limit_flags = 0;  // LimitFlag bits
  float theta_M = 0.0F, theta_L = 0.0F;
  Measurements measured;
  float reference = 0.0F;  // theta_c (or n_c)
  ControlOutput control;
  float x_R = 0.0F;
  std::int32_t dac_code = 0;
  float w1_output = 0.0F;                          // the w_1 the DAC's code outputs
  std::int32_t motor_counts = 0, load_counts = 0;  // the encoders, as the step read them
  bool identification_step = false;  // this step's w_1 was an identification's excitation
  hal::CurrentMean current;          // the board's current sense over the T_E before the step
  StepTiming timing;
};

// The answer to an identification request: refused for the drive's state, or for a field.
struct IdentificationAnswer {
  CommandStatus status = CommandStatus::Accepted;
  IdentificationField field = IdentificationField::None;
};

struct ParameterLoad {
  CommandStatus status = CommandStatus::Accepted;
  ValidationResult validation;
};

template <hal::DriveHal Hal>
class DriveController {
 public:
  explicit DriveController(Hal& hal) : hal_(hal) {
    motor_.reset(hal_.motor_encoder().read_counts());
    load_.reset(hal_.load_encoder().read_counts());
    hal_.bridge().set_enabled(false);
    hal_.current_reference().write_code(0);
  }

  // --- parameters: accepted only in DISABLED, and only when valid -----------------------
  ParameterLoad load_parameters(const ParameterSet& p) {
    ParameterLoad r;
    if (supervisor_.state() != DriveState::Disabled) {
      r.status = CommandStatus::RejectedState;
      return r;
    }
    r.validation = validate(p);
    if (r.validation.ok()) {  // a current limit the DAC cannot output is refused, not clipped
      r.validation = validate_for_dac(p, hal_.current_reference().full_scale());
    }
    if (!r.validation.ok()) {
      r.status = CommandStatus::RejectedParameters;
      return r;  // the previous set stays
    }
    parameters_ = p;
    valid_ = true;
    configure();
    return r;
  }

  ParameterLoad load_from_storage() {
    std::byte bytes[sizeof(ParameterSet)] = {};
    const std::size_t n = hal_.parameter_storage().read(std::span<std::byte>(bytes));
    ParameterSet p{};
    if (n == sizeof(ParameterSet)) {
      std::memcpy(&p, bytes, sizeof(ParameterSet));
    }
    return load_parameters(p);  // an empty or short blob fails on its magic or size
  }

  bool store_parameters() {
    if (!valid_) {
      return false;
    }
    std::byte bytes[sizeof(ParameterSet)];
    std::memcpy(bytes, &parameters_, sizeof(ParameterSet));
    return hal_.parameter_storage().write(std::span<const std::byte>(bytes));
  }

  [[nodiscard]] bool parameters_valid() const { return valid_; }
  [[nodiscard]] const ParameterSet& parameters() const { return parameters_; }

  // --- commands -----------------------------------------------------------------------------
  CommandStatus enable() {
    const CommandStatus s = supervisor_.enable(valid_);
    if (s == CommandStatus::Accepted) {
      hold_here();
    }
    apply_bridge();
    return s;
  }
  CommandStatus disable() {
    const CommandStatus s = supervisor_.disable();
    apply_bridge();
    return s;
  }
  CommandStatus controlled_stop() {
    const CommandStatus s = supervisor_.controlled_stop();
    stop_time_ = 0.0F;
    return s;
  }
  CommandStatus clear_faults() {
    if (supervisor_.fault() == FaultCode::OverCurrentTrip) {
      hal::clear_latched_trip(hal_.fault_inputs());  // a gate driver's own latch (DRV8301)
    }
    const CommandStatus s = supervisor_.clear_faults(fault_cause_gone());
    apply_bridge();
    return s;
  }
  // Starts an identification experiment at the next step, from READY, with a set valid for
  // the running parameters at the present position.
  IdentificationAnswer identify(const IdentificationSet& s) {
    if (supervisor_.state() != DriveState::Ready || !valid_) {
      return {CommandStatus::RejectedState, IdentificationField::None};
    }
    const IdentificationField field = validate(s, parameters_, measured_.theta_y);
    if (field != IdentificationField::None) {
      return {CommandStatus::RejectedValue, field};
    }
    window_origin_ = measured_.theta_y;
    identification_.start(s, parameters_.T_E, theta_M_);  // centred on the motor side
    return {supervisor_.identify(), IdentificationField::None};
  }

  // A set point applied at the next step; it also feeds the command watchdog.
  CommandStatus set_setpoint(float value) {
    if (supervisor_.state() != DriveState::Ready && supervisor_.state() != DriveState::Running) {
      return CommandStatus::RejectedState;
    }
    if (!setpoint_valid(value)) {
      return CommandStatus::RejectedValue;
    }
    reference_ = value;
    last_setpoint_step_ = clock_;
    supervisor_.on_setpoint();
    return CommandStatus::Accepted;
  }
  // A set point applied at the step whose clock reads `due` (a sequence of them makes a
  // profile); steps must not decrease.
  CommandStatus queue_setpoint(StepCount due, float value) {
    if (!valid_ || !setpoint_valid(value)) {
      return CommandStatus::RejectedValue;
    }
    if (queue_.full()) {
      return CommandStatus::RejectedQueueFull;
    }
    return queue_.push(due, value) ? CommandStatus::Accepted : CommandStatus::RejectedValue;
  }

  // The clock stands at `step` steps since boot: a board that keeps its count across a warm
  // start, and the tests that run a drive as after weeks of service.
  void set_clock(StepCount step) {
    steps_ = step;
    clock_ = valid_ ? steps_ : 0;
    last_setpoint_step_ = clock_;
  }

  // A fault the drive's communication detects (the SIL bridge's sequence check): latched with
  // the configured action, like the step's own faults.
  void report_fault(FaultCode code) {
    if (valid_) {
      supervisor_.on_fault(code, parameters_.fault_action);
      apply_bridge();
    }
  }

  // --- the control step ----------------------------------------------------------------------
  void step() {
    auto& timer = hal_.timer();
    const std::uint32_t start = timer.now_ticks();
    measure();
    apply_due_setpoints();
    detect_faults();
    excited_ = false;
    const ControlOutput out = step_output();
    write_output(out);
    const std::uint32_t end = timer.now_ticks();
    const bool overrun = telemetry_.timing.record(start, end, deadline_ticks());
    if (overrun && valid_) {
      supervisor_.on_fault(FaultCode::ControlStepOverrun, parameters_.fault_action);
      apply_bridge();
    }
    ++steps_;
    clock_ = valid_ ? steps_ : 0;
    report(out);
  }

  [[nodiscard]] const Telemetry& telemetry() const { return telemetry_; }
  [[nodiscard]] DriveState state() const { return supervisor_.state(); }
  [[nodiscard]] FaultCode fault() const { return supervisor_.fault(); }
  [[nodiscard]] bool bridge_enabled() const { return supervisor_.bridge_enabled(); }
  // Duration of the last step in microseconds (the timer's ticks converted).
  [[nodiscard]] std::uint32_t last_step_us() const {
    const std::uint64_t ticks = telemetry_.timing.last_ticks;
    return static_cast<std::uint32_t>(ticks * 1000000U / hal_.timer().ticks_per_second());
  }

 private:
  void configure() {
    speed_M_.configure(parameters_);
    speed_L_.configure(parameters_);
    speed_M_.reset(motor_.counts());
    speed_L_.reset(load_.counts());
    if (parameters_.speed_source == SpeedSource::Observer) {
      observer_M_.configure(parameters_);
      observer_L_.configure(parameters_);
      observer_M_.reset(position_of(motor_.counts(), parameters_.N_cap));
      observer_L_.reset(position_of(load_.counts(), parameters_.N_cap));
    }
    queue_.clear();
    timeout_steps_ = steps_in(parameters_.command_timeout, parameters_.T_E);
  }

  [[nodiscard]] bool two_mass() const { return is_two_mass(parameters_.structure); }

  [[nodiscard]] std::uint32_t deadline_ticks() const {
    const float ticks = parameters_.T_E * static_cast<float>(hal_.timer().ticks_per_second());
    return valid_ ? static_cast<std::uint32_t>(ticks) : 0xFFFFFFFFU;
  }

  // Largest encoder step that max_speed allows, plus one count of quantization.
  [[nodiscard]] std::int32_t max_step_counts() const {
    const float counts =
        parameters_.max_speed * parameters_.N_cap * parameters_.T_E / parameters_.T_theta;
    return static_cast<std::int32_t>(counts) + 1;
  }

  void measure() {
    const std::int32_t step_M = motor_.update(hal_.motor_encoder().read_counts());
    const std::int32_t step_L = load_.update(hal_.load_encoder().read_counts());
    telemetry_.current = hal::measured_current(hal_);  // taken at every step: one T_E's mean
    if (!valid_) {
      return;
    }
    encoder_jump_ = FaultCode::None;
    const std::int32_t limit = max_step_counts();
    if (step_M > limit || step_M < -limit) {
      encoder_jump_ = FaultCode::MotorEncoderJump;
    } else if (two_mass() && (step_L > limit || step_L < -limit)) {
      encoder_jump_ = FaultCode::LoadEncoderJump;
    }
    const float N = parameters_.N_cap;
    theta_M_ = position_of(motor_.counts(), N);  // (5.16)
    theta_L_ = position_of(load_.counts(), N);
    Measurements m;
    switch (parameters_.speed_source) {
      case SpeedSource::Difference:  // (3.7)
        m.n_M = speed_M_.update(motor_.counts());
        m.n_L = speed_L_.update(load_.counts());
        break;
      case SpeedSource::Observer:  // (3.2.3)
        m.n_M = observer_M_.correct(theta_M_);
        m.n_L = observer_L_.correct(theta_L_);
        break;
      case SpeedSource::Sensor:
        m.n_M = hal_.motor_speed_sensor().read_speed();
        m.n_L = hal_.load_speed_sensor().read_speed();
        break;
    }
    if (two_mass()) {
      m.theta_y = theta_L_;
      m.m_t = parameters_.k_t * (theta_M_ - theta_L_);  // (6.97)
    } else {
      m.theta_y = theta_M_;
      m.n_L = 0.0F;
    }
    measured_ = m;
  }

  void apply_due_setpoints() {
    float value = 0.0F;
    if (queue_.pop_due(clock_, value)) {
      (void)set_setpoint(value);
    }
  }

  [[nodiscard]] bool inside_travel() const {
    return measured_.theta_y >= parameters_.travel_min &&
           measured_.theta_y <= parameters_.travel_max;
  }

  [[nodiscard]] bool setpoint_valid(float value) const {
    if (!std::isfinite(value)) {
      return false;
    }
    if (is_speed_control(parameters_.structure)) {
      return std::fabs(value) <= parameters_.max_speed;
    }
    return value >= parameters_.travel_min && value <= parameters_.travel_max;
  }

  [[nodiscard]] bool fault_cause_gone() const {
    switch (supervisor_.fault()) {
      case FaultCode::OverCurrentTrip:
        return !hal_.fault_inputs().over_current_trip();
      case FaultCode::PowerStageNotReady:
        return hal::power_stage_ready(hal_.fault_inputs());
      case FaultCode::TravelLimit:
        return inside_travel();
      case FaultCode::InvalidParameters:
        return valid_;
      default:
        return true;  // events, not conditions
    }
  }

  void detect_faults() {
    if (!valid_) {
      return;
    }
    const FaultAction action = parameters_.fault_action;
    if (!hal::power_stage_ready(hal_.fault_inputs())) {
      supervisor_.on_fault(FaultCode::PowerStageNotReady, action);
    } else if (hal_.fault_inputs().over_current_trip()) {
      supervisor_.on_fault(FaultCode::OverCurrentTrip, action);
    }
    if (encoder_jump_ != FaultCode::None) {
      supervisor_.on_fault(encoder_jump_, action);
    }
    if (!inside_travel()) {
      supervisor_.on_fault(FaultCode::TravelLimit, action);
    }
    if (supervisor_.state() == DriveState::Running && parameters_.command_timeout > 0.0F &&
        clock_ - last_setpoint_step_ > timeout_steps_) {
      supervisor_.on_fault(FaultCode::CommandTimeout, action);
    }
    apply_bridge();
  }

  // Reference and integrator that hold the present position without a bump.
  void hold_here() {
    reference_ = is_speed_control(parameters_.structure) ? 0.0F : measured_.theta_y;
    state_ = {integrator_at_rest(parameters_, measured_.theta_y), {}};  // no load known yet
    motion_ = {};
    stop_time_ = 0.0F;
  }

  // Controlled stop (supervisor.hpp): the speed limit ramps to zero over stop_ramp_time.
  [[nodiscard]] float stop_scale() const {
    if (!supervisor_.stop_requested()) {
      return 1.0F;
    }
    const float s = 1.0F - stop_time_ / parameters_.stop_ramp_time;
    return s > 0.0F ? s : 0.0F;
  }

  ControlOutput control() {
    ControlInputs in;
    in.reference = reference_;
    if (supervisor_.stop_requested()) {
      stop_time_ += parameters_.T_E;
      in.speed_limit_scale = stop_scale();
      in.force_speed_limit = true;  // the stop ramps the limit even without speed limiting
      if (is_speed_control(parameters_.structure)) {
        in.reference = reference_ * in.speed_limit_scale;  // ramp the speed set point
      }
    }
    const bool curve = uses_braking_curve(parameters_);
    if (curve) {  // the speed the braking curve plans with, then the motion of this step's w_1
      measured_.i_plan = motion_.current;  // before the estimate re-anchors the model
      measured_.n_plan = estimate_motion(parameters_, motion_, measured_.theta_y, measured_.n_M).n;
    }
    ControlOutput out = control_step(parameters_, state_, measured_, in);
    if (curve) {
      predict_motion(parameters_, motion_, out.braking_next, out.w1 / parameters_.gains.k_i);
    }
    state_.x_R = out.x_R_next;  // member by member: no temporary state to copy
    state_.braking = out.braking_next;
    if (supervisor_.stop_requested() && in.speed_limit_scale == 0.0F &&
        std::fabs(measured_.n_M) <= standstill_speed()) {
      hold_here();
      supervisor_.on_stop_complete();
    }
    return out;
  }

  // The identification's step: its excitation while the axis stays inside the window and
  // below the speed limit, else a controlled stop with the fault that says which it left;
  // after its duration, READY. The reference and the integrator follow the axis, so that
  // every way out of the experiment is bumpless.
  ControlOutput excite() {
    const IdentificationSet& s = identification_.set();
    const float speed = std::fmax(std::fabs(measured_.n_M), std::fabs(measured_.n_L));
    FaultCode abort = FaultCode::None;
    if (std::fabs(measured_.theta_y - window_origin_) > s.travel) {
      abort = FaultCode::IdentificationTravel;
    } else if (speed > s.speed_limit) {
      abort = FaultCode::IdentificationSpeed;
    }
    hold_here();
    if (abort != FaultCode::None) {
      supervisor_.on_fault(abort, FaultAction::ControlledStop);
      return control();
    }
    if (identification_.finished()) {
      supervisor_.on_identification_end();
      return control();
    }
    // The centring loop on the motor's position and speed, collocated with the current: a PD
    // on the motor side of an elastic axis damps it whatever the resonance; on the load's it
    // may drive the resonance unstable (non-collocated).
    const float limit = parameters_.gains.k_i * parameters_.i_max;
    const float w = identification_.step(theta_M_, measured_.n_M);
    ControlOutput out;
    out.w1 = w > limit ? limit : w < -limit ? -limit : w;
    out.current.active = out.w1 != w;
    excited_ = true;
    return out;
  }

  // This step's output: the identification's, the control law's, or none while the axis is
  // tracked (each built in place: no copy of the output in the step).
  ControlOutput step_output() {
    if (supervisor_.identifying()) {
      return excite();
    }
    if (supervisor_.controlling() && valid_) {
      return control();
    }
    track();
    return {};
  }

  // One count per step: the speed quantum of (3.9) with m = 1.
  [[nodiscard]] float standstill_speed() const { return speed_quantum(parameters_); }

  // Bridge off: follow the plant so that enabling is bumpless.
  void track() {
    if (valid_) {
      hold_here();
    }
  }

  void write_output(const ControlOutput& out) {
    auto& dac = hal_.current_reference();
    std::int32_t code = 0;
    if (supervisor_.controlling() && valid_) {
      const float scaled = out.w1 / dac.full_scale() * static_cast<float>(dac.max_code());
      const float max = static_cast<float>(dac.max_code());
      code = static_cast<std::int32_t>(std::lround(scaled > max    ? max
                                                   : scaled < -max ? -max
                                                                   : scaled));
    }
    dac.write_code(code);
    dac_code_ = code;
    dac_w1_ = static_cast<float>(code) * dac.full_scale() / static_cast<float>(dac.max_code());
    if (valid_ && parameters_.speed_source == SpeedSource::Observer) {
      // In sliding mode the current equals its reference (4.11): i = w_1 / k_i.
      float current = supervisor_.controlling() ? dac_w1_ / parameters_.gains.k_i : 0.0F;
      if (uses_braking_curve(parameters_)) {
        // The inertia the braking curve has seen (T_m over its ratio, 5.85): the observer's
        // model then brakes as the axis does, so that its torque state keeps no error of
        // inertia into the hold.
        current *= state_.braking.acceleration_ratio;
      }
      observer_M_.predict(current);
      observer_L_.predict(current);
    }
  }

  void apply_bridge() { hal_.bridge().set_enabled(supervisor_.bridge_enabled()); }

  void report(const ControlOutput& out) {
    telemetry_.step = clock_;
    telemetry_.state = supervisor_.state();
    telemetry_.fault = supervisor_.fault();
    const unsigned current = out.current.active ? unsigned{kCurrentLimitActive} : 0U;
    const unsigned speed = out.speed.active ? unsigned{kSpeedLimitActive} : 0U;
    telemetry_.limit_flags = static_cast<std::uint8_t>(current | speed);
    telemetry_.theta_M = theta_M_;
    telemetry_.theta_L = theta_L_;
    telemetry_.measured = measured_;
    telemetry_.reference = reference_;
    telemetry_.control = out;
    telemetry_.x_R = state_.x_R;
    telemetry_.dac_code = dac_code_;
    telemetry_.w1_output = dac_w1_;
    telemetry_.motor_counts = motor_.counts();
    telemetry_.load_counts = load_.counts();
    telemetry_.identification_step = excited_;
  }

  Hal& hal_;
  ParameterSet parameters_{};
  bool valid_ = false;
  Supervisor supervisor_;
  EncoderPosition motor_, load_;
  SpeedByDifference speed_M_, speed_L_;
  DigitalSpeedObserver observer_M_, observer_L_;
  SetpointQueue queue_;
  ControllerState state_;
  Measurements measured_;
  MotionHistory motion_;  // the braking curve's motion estimate (estimate_motion)
  FaultCode encoder_jump_ = FaultCode::None;
  float theta_M_ = 0.0F, theta_L_ = 0.0F;
  float reference_ = 0.0F;
  StepCount steps_ = 0;               // steps since boot
  StepCount clock_ = 0;               // steps_ once a set is valid (T_E known), else 0
  StepCount last_setpoint_step_ = 0;  // the command watchdog's last feed
  StepCount timeout_steps_ = 1;       // command_timeout in steps
  float stop_time_ = 0.0F;
  std::int32_t dac_code_ = 0;
  float dac_w1_ = 0.0F;
  IdentificationExcitation identification_;
  float window_origin_ = 0.0F;  // the controlled position the experiment started at
  bool excited_ = false;        // this step's w_1 came from identification_
  Telemetry telemetry_;
};

}  // namespace slimo::firmware
