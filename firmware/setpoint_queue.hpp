// A bounded sequence of set points, each applied when the controller's clock reaches its
// step (a step of the set point is a sequence of one). Steps must not decrease.
#pragma once

#include <cstdint>

#include "firmware/step_clock.hpp"

namespace slimo::firmware {

class SetpointQueue {
 public:
  static constexpr std::uint8_t kCapacity = 16;

  // False when full or when `due` is earlier than the last queued one.
  bool push(StepCount due, float value) {
    if (count_ == kCapacity || (count_ > 0 && due < entries_[last()].due)) {
      return false;
    }
    entries_[(head_ + count_) % kCapacity] = {due, value};
    ++count_;
    return true;
  }
  // Pops the newest entry due at step `now`; returns false when none is due.
  bool pop_due(StepCount now, float& value) {
    bool any = false;
    while (count_ > 0 && entries_[head_].due <= now) {
      value = entries_[head_].value;
      head_ = static_cast<std::uint8_t>((head_ + 1U) % kCapacity);
      --count_;
      any = true;
    }
    return any;
  }
  void clear() { head_ = count_ = 0; }
  [[nodiscard]] bool full() const { return count_ == kCapacity; }
  [[nodiscard]] std::uint8_t size() const { return count_; }

 private:
  struct Entry {
    StepCount due = 0;
    float value = 0.0F;
  };
  [[nodiscard]] std::uint8_t last() const {
    return static_cast<std::uint8_t>((head_ + count_ - 1U) % kCapacity);
  }
  Entry entries_[kCapacity] = {};
  std::uint8_t head_ = 0;
  std::uint8_t count_ = 0;
};

}  // namespace slimo::firmware
