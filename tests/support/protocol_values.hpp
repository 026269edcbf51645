// Raw values for the signals of a message of the firmware's tables: its limits and, in
// between, random ones.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "firmware/protocol/protocol_definition.hpp"

namespace slimo::testing {

// pick 0: every signal at its raw minimum; 1: at its maximum; else uniform in its range.
inline std::array<std::int64_t, firmware::protocol::kMaxSignals> raw_values(
    const firmware::protocol::MessageDefinition& m, std::mt19937& rng, int pick) {
  std::array<std::int64_t, firmware::protocol::kMaxSignals> raw{};
  for (std::uint8_t k = 0; k < m.signal_count; ++k) {
    const auto& s = m.signals[k];
    std::uniform_int_distribution<std::int64_t> any(s.raw_min, s.raw_max);
    raw[k] = pick == 0 ? s.raw_min : pick == 1 ? s.raw_max : any(rng);
  }
  return raw;
}

}  // namespace slimo::testing
