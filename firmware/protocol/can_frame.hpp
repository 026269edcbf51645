// One classic CAN frame, as every node, transport and log of slimo sees it: an 11-bit
// (standard) or 29-bit (extended) identifier, up to 8 data bytes, and the remote and error
// flags of SocketCAN's struct can_frame. Plain data: no heap, the same on host and target.
#pragma once

#include <array>
#include <cstdint>

namespace slimo::firmware::protocol {

inline constexpr std::uint32_t kStandardIdMask = 0x7FFU;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFU;
inline constexpr std::uint8_t kMaxDataLength = 8;

struct CanFrame {
  std::uint32_t id = 0;     // without flag bits: <= 0x7FF standard, <= 0x1FFFFFFF extended
  std::uint8_t length = 0;  // data bytes, 0..8 (for a remote frame: the requested length)
  bool extended = false;
  bool remote = false;  // RTR: no data is carried
  bool error = false;   // an error frame: id holds the CAN_ERR_* class bits
  std::array<std::uint8_t, kMaxDataLength> data{};

  bool operator==(const CanFrame&) const = default;
};

// A frame is well formed when its id fits its format and its length is at most 8.
[[nodiscard]] constexpr bool well_formed(const CanFrame& f) {
  const std::uint32_t mask = f.extended || f.error ? kExtendedIdMask : kStandardIdMask;
  return f.id <= mask && f.length <= kMaxDataLength;
}

}  // namespace slimo::firmware::protocol
