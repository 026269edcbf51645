// What an identification experiment measured, as the host has it: the drive's samples
// (IdentificationSample, one per T_E) turned into a time series, the encoder counters unwrapped
// from their 20 low bits. The sequence numbers are checked: a lost sample is an error, never
// a silently shorter record.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "sil/controller_link.hpp"

namespace slimo::identification {

struct ExperimentRecord {
  double T_E = 0.0;                 // s between samples
  std::vector<double> w1;           // the DAC's w_1 from each sample to the next
  std::vector<std::int64_t> motor;  // counts since the first sample
  std::vector<std::int64_t> load;   // likewise (the two-mass axis' load encoder)
  // The board's measured current (IdentificationCurrent), the mean over each interval from a
  // sample to the next; empty when the drive does not measure it. The last interval, after
  // the last sample, holds the one before (no sample's value depends on it).
  std::vector<double> current;
  [[nodiscard]] std::size_t size() const { return w1.size(); }
  [[nodiscard]] double duration() const { return static_cast<double>(size()) * T_E; }
};

// The record of the samples (t, reading) a SIL run or a log gave, in order; throws
// std::invalid_argument naming the first gap in the sequence, a sample without the measured
// current the others have, or when there are fewer than `minimum` samples. The current a
// sample carries is the mean over the interval before it: interval k's is sample k + 1's.
[[nodiscard]] ExperimentRecord record_of(
    const std::vector<std::pair<double, sil::IdentificationReading>>& samples, double T_E,
    std::size_t minimum = 20);

// The direction of motion around each sample of an encoder's counts, from the counts 6 samples
// apart: +1, -1, or 0 near rest (fewer than two counts moved).
[[nodiscard]] std::vector<int> directions(const std::vector<std::int64_t>& counts);

}  // namespace slimo::identification
