// The host implementation of the drive HAL, for the SIL and the tests.
//
// Every input is a plain member the SIL sets before each step (encoder counters, fault
// input, speed sensors, the current sense's mean) and every output one it reads after (DAC code,
// bridge). The timer is virtual by default (lockstep: the SIL owns time), or the host's steady
// clock for measuring the real cost of a step. Fixed-size storage only.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "hal/drive_hal.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::hal::host {

using sil_bridge::Bridge;
using sil_bridge::CurrentInput;
using sil_bridge::CurrentReference;
using sil_bridge::Encoder;
using sil_bridge::SpeedInput;

struct Faults {
  bool over_current = false;
  [[nodiscard]] bool over_current_trip() const { return over_current; }
};

struct Timer {
  enum class Mode { Virtual, SteadyClock };
  Mode mode = Mode::Virtual;
  std::uint32_t ticks = 0;
  std::uint32_t advance_per_read = 0;  // virtual: a step costs this many ticks per reading
  static constexpr std::uint32_t kTicksPerSecond = 1'000'000'000U;  // ns
  std::uint32_t now_ticks() {
    if (mode == Mode::SteadyClock) {
      const auto ns = std::chrono::steady_clock::now().time_since_epoch();
      return static_cast<std::uint32_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(ns).count());
    }
    const std::uint32_t t = ticks;
    ticks += advance_per_read;
    return t;
  }
  [[nodiscard]] std::uint32_t ticks_per_second() const { return kTicksPerSecond; }
};

struct Storage {
  std::array<std::byte, 1024> bytes{};
  std::size_t used = 0;
  bool write(std::span<const std::byte> in) {
    if (in.size() > bytes.size()) {
      return false;
    }
    std::memcpy(bytes.data(), in.data(), in.size());
    used = in.size();
    return true;
  }
  std::size_t read(std::span<std::byte> out) const {
    const std::size_t n = std::min(out.size(), used);
    std::memcpy(out.data(), bytes.data(), n);
    return n;
  }
};

class HostHal {
 public:
  Encoder& motor_encoder() { return motor; }
  Encoder& load_encoder() { return load; }
  CurrentReference& current_reference() { return dac; }
  Bridge& bridge() { return power; }
  Faults& fault_inputs() { return faults; }
  Timer& timer() { return clock; }
  Storage& parameter_storage() { return nvm; }
  SpeedInput& motor_speed_sensor() { return motor_speed; }
  SpeedInput& load_speed_sensor() { return load_speed; }
  CurrentInput& current_sense() { return current; }

  Encoder motor, load;
  CurrentReference dac;
  Bridge power;
  Faults faults;
  Timer clock;
  Storage nvm;
  SpeedInput motor_speed, load_speed;
  CurrentInput current;
};

static_assert(sil_bridge::BridgedHal<HostHal>);

}  // namespace slimo::hal::host
