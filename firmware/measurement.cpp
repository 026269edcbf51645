#include "firmware/measurement.hpp"

namespace slimo::firmware {

void EncoderPosition::reset(std::uint32_t raw) {
  last_raw_ = raw;
  counts_ = 0;
}

std::int32_t EncoderPosition::update(std::uint32_t raw) {
  // Two's-complement difference: correct across the 2^32 wrap of the counter.
  const auto step = static_cast<std::int32_t>(raw - last_raw_);
  last_raw_ = raw;
  counts_ += step;
  return step;
}

void SpeedByDifference::configure(const ParameterSet& p) {
  m_ = p.difference_samples;
  scale_ = speed_quantum(p, m_);  // (3.7), (3.9)
}

void SpeedByDifference::reset(std::int32_t counts) {
  for (auto& h : history_) {
    h = counts;
  }
  newest_ = 0;
}

float SpeedByDifference::update(std::int32_t counts) {
  // history_ holds the last m + 1 positions in a ring; the oldest is m steps back.
  newest_ = static_cast<std::uint8_t>((newest_ + 1U) % (m_ + 1U));
  history_[newest_] = counts;
  const std::uint8_t oldest = static_cast<std::uint8_t>((newest_ + 1U) % (m_ + 1U));
  return static_cast<float>(counts - history_[oldest]) * scale_;
}

}  // namespace slimo::firmware
