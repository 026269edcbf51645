// CAN frames for tests, built the short way: frame(0x123, {0x11, 0x22}), remote(0x7FF, 8).
#pragma once

#include <cstdint>
#include <initializer_list>

#include "firmware/protocol/can_frame.hpp"

namespace slimo::testing {

inline firmware::protocol::CanFrame frame(std::uint32_t id,
                                          std::initializer_list<std::uint8_t> bytes,
                                          bool extended = false) {
  firmware::protocol::CanFrame f;
  f.id = id;
  f.extended = extended;
  for (const std::uint8_t b : bytes) {
    f.data[f.length++] = b;
  }
  return f;
}

inline firmware::protocol::CanFrame remote(std::uint32_t id, std::uint8_t length,
                                           bool extended = false) {
  firmware::protocol::CanFrame f;
  f.id = id;
  f.length = length;
  f.extended = extended;
  f.remote = true;
  return f;
}

}  // namespace slimo::testing
