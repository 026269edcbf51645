// The HAL parts a SIL bridge stands in for: in a SIL or PIL run there is no encoder, DAC or
// bridge hardware, so the plant's samples set the encoder counters and speed sensors, and
// the DAC code and bridge enable the firmware writes are sent back to the plant. Plain data:
// the host HAL (hal/host) and the QEMU board (hal/mps2_an386) use the same parts.
#pragma once

#include <algorithm>
#include <cstdint>

#include "hal/drive_hal.hpp"

namespace slimo::hal::sil_bridge {

struct Encoder {
  std::uint32_t counts = 0;  // wraps like a hardware counter
  [[nodiscard]] std::uint32_t read_counts() const { return counts; }
};

// A signed DAC: codes -max_code..+max_code map linearly to -full_scale..+full_scale.
struct CurrentReference {
  std::int32_t code = 0;
  std::int32_t max = 2047;  // 12-bit signed
  float scale = 1.25F;      // w_1 at +max (per-unit)
  void write_code(std::int32_t c) { code = std::clamp(c, -max, max); }
  [[nodiscard]] std::int32_t max_code() const { return max; }
  [[nodiscard]] float full_scale() const { return scale; }
  [[nodiscard]] float value() const {  // the w_1 the analog loop receives
    return static_cast<float>(code) * scale / static_cast<float>(max);
  }
};

struct Bridge {
  bool on = false;
  void set_enabled(bool enabled) { on = enabled; }
  [[nodiscard]] bool enabled() const { return on; }
};

struct SpeedInput {
  float speed = 0.0F;
  [[nodiscard]] float read_speed() const { return speed; }
};

// The current sense a bridge sets (SilCurrent) before the step that takes it: a mean is taken
// once, so that a step without a new SilCurrent measures nothing.
struct CurrentInput {
  CurrentMean latest;
  CurrentMean take_mean() {
    const CurrentMean m = latest;
    latest = {};
    return m;
  }
};

// A HAL whose encoders, speed sensors, DAC and bridge are the parts above, reachable by the
// bridge (firmware/sil_bridge_node.hpp).
template <class H>
concept BridgedHal = DriveHal<H> && requires(H& h) {
  { h.motor } -> std::same_as<Encoder&>;
  { h.load } -> std::same_as<Encoder&>;
  { h.dac } -> std::same_as<CurrentReference&>;
  { h.power } -> std::same_as<Bridge&>;
  { h.motor_speed } -> std::same_as<SpeedInput&>;
  { h.load_speed } -> std::same_as<SpeedInput&>;
  { h.current } -> std::same_as<CurrentInput&>;
};

}  // namespace slimo::hal::sil_bridge
