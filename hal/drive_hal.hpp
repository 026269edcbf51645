// The hardware interfaces of a motor-drive board, as the firmware sees them.
//
// Each board (hal/<board>/) and the host used by the SIL and the tests (hal/host/) provides a
// type modelling DriveHal; the firmware is a template over it, so the same control code runs
// on both without virtual calls. Only this folder knows the hardware.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

namespace slimo::hal {

// An incremental encoder: a free-running counter that wraps modulo 2^32. The firmware takes
// differences of successive readings as int32 (wrap-safe).
template <class E>
concept IncrementalEncoder = requires(E& e) {
  { e.read_counts() } -> std::same_as<std::uint32_t>;
};

// The current reference w_1 for the analog hysteresis current loop: a DAC (or comparator
// reference) with a given resolution; codes beyond the range saturate.
template <class D>
concept CurrentReferenceOutput = requires(D& d, std::int32_t code) {
  { d.write_code(code) } -> std::same_as<void>;
  { d.max_code() } -> std::same_as<std::int32_t>;  // code for +full scale
  { d.full_scale() } -> std::same_as<float>;       // w_1 (per-unit) at max_code
};

// Bridge enable (power stage on) or inhibit (transistors off: the machine coasts).
template <class B>
concept BridgeEnable = requires(B& b, bool on) {
  { b.set_enabled(on) } -> std::same_as<void>;
  { b.enabled() } -> std::same_as<bool>;
};

// Hardware fault inputs latched by the power stage. A board whose power stage has a bring-up
// (a gate driver configured over SPI) may also say whether it came up: power_stage_ready();
// the firmware then latches PowerStageNotReady rather than a trip the hardware never had. A
// gate driver that latches its own trip may offer clear_latched_trip(), which the firmware's
// clear_faults calls before it asks whether the trip's cause is gone.
template <class F>
concept FaultInputs = requires(F& f) {
  { f.over_current_trip() } -> std::same_as<bool>;
};

template <class F>
[[nodiscard]] bool power_stage_ready(F& f) {
  if constexpr (requires {
                  { f.power_stage_ready() } -> std::same_as<bool>;
                }) {
    return f.power_stage_ready();
  } else {
    return true;
  }
}

template <class F>
void clear_latched_trip(F& f) {
  if constexpr (requires { f.clear_latched_trip(); }) {
    f.clear_latched_trip();
  }
}

// A monotonic timer for timing the control step.
template <class T>
concept MonotonicTimer = requires(T& t) {
  { t.now_ticks() } -> std::same_as<std::uint32_t>;  // wraps modulo 2^32
  { t.ticks_per_second() } -> std::same_as<std::uint32_t>;
};

// Non-volatile parameter storage: one blob.
template <class S>
concept ParameterStorage = requires(S& s, std::span<const std::byte> in, std::span<std::byte> out) {
  { s.write(in) } -> std::same_as<bool>;
  { s.read(out) } -> std::same_as<std::size_t>;  // bytes read, 0 when empty
};

// An optional speed sensor (tachometer, or the SIL's ideal speed); per-unit speed.
template <class S>
concept SpeedSensor = requires(S& s) {
  { s.read_speed() } -> std::same_as<float>;
};

// An optional sense of the motor current where the board measures it (its shunts' ADC; the
// SIL's plant): the mean of what it sampled since the last take, per-unit (I_n), with the
// number of samples (0: none since). A board with a current sense gives current_sense(); the
// drive takes it at every step (measured_current) and streams it while it identifies.
struct CurrentMean {
  float mean = 0.0F;
  std::uint16_t samples = 0;
};

template <class C>
concept CurrentSense = requires(C& c) {
  { c.take_mean() } -> std::same_as<CurrentMean>;
};

// The mean since the last call of a board's current sense; none on a board without one.
template <class H>
[[nodiscard]] CurrentMean measured_current(H& h) {
  if constexpr (requires {
                  { h.current_sense() } -> CurrentSense;
                }) {
    return h.current_sense().take_mean();
  } else {
    return {};
  }
}

// Everything the firmware needs from a board.
template <class H>
concept DriveHal = requires(H& h) {
  { h.motor_encoder() } -> IncrementalEncoder;
  { h.load_encoder() } -> IncrementalEncoder;
  { h.current_reference() } -> CurrentReferenceOutput;
  { h.bridge() } -> BridgeEnable;
  { h.fault_inputs() } -> FaultInputs;
  { h.timer() } -> MonotonicTimer;
  { h.parameter_storage() } -> ParameterStorage;
  { h.motor_speed_sensor() } -> SpeedSensor;
  { h.load_speed_sensor() } -> SpeedSensor;
};

}  // namespace slimo::hal
