// Stack high-water mark by stack painting: at reset the unused stack is filled with a
// pattern; the deepest word no longer holding it is the most stack ever used.
#pragma once

#include <cstdint>

extern "C" std::uint32_t __stack_bottom, __stack_top;

namespace slimo::hal::mps2_an386 {

inline constexpr std::uint32_t kStackPaint = 0xC5C5C5C5U;

// Paints from the bottom of the stack up to a little below the caller's frame (the reset
// handler's, the only frame alive then).
inline void paint_stack() {
  std::uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  constexpr int kMargin = 16;  // words left alone below the live frame
  for (std::uint32_t* p = &__stack_bottom; p < sp - kMargin; ++p) {
    *p = kStackPaint;
  }
}

[[nodiscard]] inline std::uint32_t stack_size_bytes() {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(&__stack_bottom));
}

// Bytes of stack ever used: from the top down to the lowest word not holding the paint.
[[nodiscard]] inline std::uint32_t stack_used_bytes() {
  const std::uint32_t* p = &__stack_bottom;
  while (p < &__stack_top && *p == kStackPaint) {
    ++p;
  }
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

}  // namespace slimo::hal::mps2_an386
