#include "hal/cortex_m/retained_storage.hpp"

#include <array>
#include <cstdint>
#include <cstring>

namespace slimo::hal::cortex_m {

namespace {

// Not cleared at reset (.noinit). After a power-up it holds garbage: the parameter set's own
// magic and CRC-32 reject that when the drive loads it.
struct Retained {
  std::uint32_t length;
  std::array<std::byte, 1024> bytes;
};
Retained retained __attribute__((section(".noinit")));

}  // namespace

bool RetainedStorage::write(std::span<const std::byte> in) {
  if (in.size() > retained.bytes.size()) {
    return false;
  }
  std::memcpy(retained.bytes.data(), in.data(), in.size());
  retained.length = static_cast<std::uint32_t>(in.size());
  return true;
}

std::size_t RetainedStorage::read(std::span<std::byte> out) const {
  if (retained.length > retained.bytes.size()) {
    return 0;
  }
  const std::size_t n = out.size() < retained.length ? out.size() : retained.length;
  std::memcpy(out.data(), retained.bytes.data(), n);
  return n;
}

}  // namespace slimo::hal::cortex_m
