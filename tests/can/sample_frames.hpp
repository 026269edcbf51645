// Frames of every kind the candump log holds, with increasing times (log2asc prints times
// relative to the first frame, python-can's writer clamps times that go back).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "tests/support/can_frames.hpp"

namespace slimo::can::testing {

using slimo::testing::frame;
using slimo::testing::remote;

// An error frame of SocketCAN: the CAN_ERR_* class in the id, 8 data bytes. The classes here
// include CAN_ERR_BUSERROR (0x80), the only ones python-can reads as error frames.
inline CanFrame error_frame(std::uint32_t error_class, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f = frame(error_class, bytes);
  f.error = true;
  return f;
}

// Standard and extended frames of 0..8 bytes, the largest ids, extended frames with small
// ids, remote frames with and without a length, error frames, both directions and none, two
// interfaces.
inline std::vector<LoggedFrame> every_kind() {
  const std::vector<std::pair<CanFrame, char>> frames{
      {frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), 0},
      {frame(0x000, {}), 'R'},
      {frame(0x7FF, {0, 1, 2, 3, 4, 5, 6, 0xFF}), 'T'},
      {frame(0x101, {0x11}), 0},
      {frame(0x102, {0x11, 0x22}), 0},
      {frame(0x103, {0x11, 0x22, 0x33}), 'R'},
      {frame(0x105, {0x11, 0x22, 0x33, 0x44, 0x55}), 'T'},
      {frame(0x106, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66}), 0},
      {frame(0x107, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77}), 0},
      {frame(0x12345678, {0x01, 0x02}, true), 'T'},
      {frame(0x1FFFFFFF, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}, true), 'R'},
      {frame(0x00000001, {}, true), 0},
      {frame(0x7FF, {0xA5}, true), 0},
      {remote(0x7FF, 5), 0},
      {remote(0x000, 0), 'R'},
      {remote(0x1ABCDEF0, 8, true), 'T'},
      {remote(0x00000123, 0, true), 0},
      {error_frame(0x080, {0, 0, 0x08, 0, 0, 0, 0, 0}), 0},
      {error_frame(0x0A4, {0, 0x04, 0x01, 0, 0, 0, 0x7F, 0x80}), 'R'},
  };
  std::vector<LoggedFrame> logged;
  std::int64_t time_us = 1436509052249713;  // candump's own example
  for (std::size_t i = 0; i < frames.size(); ++i) {
    logged.push_back({time_us, i % 4 == 3 ? "can1" : "vcan0", frames[i].first, frames[i].second});
    time_us += 1 + static_cast<std::int64_t>(i) * 999'999;  // spans µs to seconds
  }
  return logged;
}

}  // namespace slimo::can::testing
