#include "identification/experiment_record.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "firmware/measurement.hpp"

namespace slimo::identification {

namespace {

// The measured mean current of each interval (sample k + 1's is interval k's), or none when
// the drive streamed none; a sample missing it, once the others have it, is a lost frame.
std::vector<double> measured_current(
    const std::vector<std::pair<double, sil::IdentificationReading>>& samples) {
  const bool measured =
      samples.size() > 1 && std::any_of(samples.begin() + 1, samples.end(),
                                        [](const auto& s) { return s.second.current.has_value(); });
  if (!measured) {
    return {};
  }
  std::vector<double> current;
  current.reserve(samples.size());
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const auto& [t, s] = samples[k];
    if (!s.current || !std::isfinite(*s.current)) {
      throw std::invalid_argument(fmt::format(
          "the measured current of the identification sample at t = {:.4f} s (sequence {}) is "
          "missing while the others carry it: its IdentificationCurrent frame was lost (or "
          "refused: slimo decode lists a log's refused lines); record the bus again",
          t, s.sequence));
    }
    current.push_back(*s.current);
  }
  current.push_back(current.back());  // after the last sample: no value depends on it
  return current;
}

}  // namespace

ExperimentRecord record_of(
    const std::vector<std::pair<double, sil::IdentificationReading>>& samples, double T_E,
    std::size_t minimum) {
  if (samples.size() < minimum) {
    throw std::invalid_argument(fmt::format(
        "the experiment has {} samples, fewer than the {} a fit needs: no identification "
        "experiment ran (is the drive READY with valid parameters?), or it was cut short",
        samples.size(), minimum));
  }
  ExperimentRecord r;
  r.T_E = T_E;
  r.w1.reserve(samples.size());
  std::int64_t motor = 0, load = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto& [t, s] = samples[k];
    if (k > 0) {
      const auto& previous = samples[k - 1].second;
      if (static_cast<std::uint8_t>(previous.sequence + 1U) != s.sequence) {
        throw std::invalid_argument(fmt::format(
            "identification sample lost at t = {:.4f} s (sequence {} after {}): the record is "
            "not continuous; record the bus again (a logger that keeps up, a quieter bus)",
            t, s.sequence, previous.sequence));
      }
      motor += firmware::counter_step(previous.motor_counts, s.motor_counts,
                                      sil::kIdentificationCountsMask);
      load += firmware::counter_step(previous.load_counts, s.load_counts,
                                     sil::kIdentificationCountsMask);
    }
    r.motor.push_back(motor);
    r.load.push_back(load);
    r.w1.push_back(s.w1);
  }
  r.current = measured_current(samples);
  return r;
}

std::vector<int> directions(const std::vector<std::int64_t>& counts) {
  constexpr std::size_t m = 3;
  std::vector<int> s(counts.size(), 0);
  for (std::size_t k = m; k + m < counts.size(); ++k) {
    const std::int64_t moved = counts[k + m] - counts[k - m];
    s[k] = moved >= 2 ? 1 : moved <= -2 ? -1 : 0;
  }
  return s;
}

}  // namespace slimo::identification
