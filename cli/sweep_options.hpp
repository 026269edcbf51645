// The flags of `slimo sweep` beyond the design flags: --vary, --scale-gain, --shard.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "design/sensitivity_sweep.hpp"

namespace slimo::cli {

// NAME=LO:HI:STEP for `flag`; an empty text gives no axis. Throws DesignError or
// std::runtime_error with a sentence naming the flag and the bad part.
[[nodiscard]] std::optional<design::GridAxis> parse_grid_axis(const std::string& text,
                                                              const std::string& flag);

// The tables after --merge (sweep, campaign): CLI11 gives a --merge without its tables the next
// flag as a value, which this refuses with what to write instead.
[[nodiscard]] CLI::Validator shard_tables_check();

// I/N with 1 <= I <= N <= kMaxSweepPoints; an empty text is 1/1.
[[nodiscard]] design::Shard parse_shard(const std::string& text);

}  // namespace slimo::cli
