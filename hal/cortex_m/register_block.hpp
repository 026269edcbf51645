// A peripheral's registers as a driver sees them: read and write a 32-bit register at an
// offset. On the target a driver takes a MemoryMapped block at the peripheral's base address;
// on the host its tests give it a register-level model of the peripheral written from the
// reference manual (tests/hal/), so that a driver's error shows on a machine without the chip.
#pragma once

#include <concepts>
#include <cstdint>

#include "hal/cortex_m/registers.hpp"

namespace slimo::hal::cortex_m {

template <class R>
concept RegisterBlock = requires(R& r, std::uint32_t offset, std::uint32_t value) {
  { r.read(offset) } -> std::same_as<std::uint32_t>;
  {r.write(offset, value)};
};

// The registers at `base` in the address space.
struct MemoryMapped {
  std::uintptr_t base;
  [[nodiscard]] std::uint32_t read(std::uint32_t offset) const { return reg(base + offset); }
  void write(std::uint32_t offset, std::uint32_t value) const { reg(base + offset) = value; }
};

static_assert(RegisterBlock<MemoryMapped>);

}  // namespace slimo::hal::cortex_m
