// Stack high-water mark by stack painting: at reset the unused stack is filled with a
// pattern; the deepest word no longer holding it is the most stack ever used.
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" std::uint32_t linker_stack_bottom[], linker_stack_top[];  // from the linker script

namespace slimo::hal::cortex_m {

inline constexpr std::uint32_t kStackPaint = 0xC5C5C5C5U;

// 32-bit words from one linker symbol to another (addresses, not pointers into one object).
[[nodiscard]] inline std::size_t words_between(const std::uint32_t* begin,
                                               const std::uint32_t* end) {
  return (reinterpret_cast<std::uintptr_t>(end) - reinterpret_cast<std::uintptr_t>(begin)) /
         sizeof(std::uint32_t);
}

// Paints from the bottom of the stack up to a little below the caller's frame (the reset
// handler's, the only frame alive then).
inline void paint_stack() {
  const std::uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  constexpr std::size_t kMargin = 16;  // words left alone below the live frame
  const std::size_t words = words_between(linker_stack_bottom, sp) - kMargin;
  for (std::size_t k = 0; k < words; ++k) {
    linker_stack_bottom[k] = kStackPaint;
  }
}

[[nodiscard]] inline std::uint32_t stack_size_bytes() {
  return static_cast<std::uint32_t>(words_between(linker_stack_bottom, linker_stack_top) * 4U);
}

// Bytes of stack ever used: from the top down to the lowest word not holding the paint.
[[nodiscard]] inline std::uint32_t stack_used_bytes() {
  const std::size_t words = words_between(linker_stack_bottom, linker_stack_top);
  std::size_t untouched = 0;
  while (untouched < words && linker_stack_bottom[untouched] == kStackPaint) {
    ++untouched;
  }
  return static_cast<std::uint32_t>((words - untouched) * 4U);
}

}  // namespace slimo::hal::cortex_m
