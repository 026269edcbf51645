// A parameter blob kept in RAM across resets (.noinit), for a board without flash to write
// (the QEMU machines): the set's own magic and CRC-32 reject the garbage of a power-up. A
// hal::ParameterStorage.
#pragma once

#include <cstddef>
#include <span>

namespace slimo::hal::cortex_m {

class RetainedStorage {
 public:
  bool write(std::span<const std::byte> in);
  std::size_t read(std::span<std::byte> out) const;
};

}  // namespace slimo::hal::cortex_m
