#include "identification/logged_experiment.hpp"

#include <algorithm>
#include <string_view>

#include "firmware/protocol/protocol_tables.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace slimo::identification {

namespace {

namespace fw = firmware::protocol;

// The sample as the firmware's codec reads it (its float arithmetic: the same w_1 as a SIL
// run's over the bus).
sil::IdentificationReading reading_of(const can::FrameDecoding& d) {
  namespace S = fw::signal::IdentificationSample;
  fw::DecodedFrame frame;
  frame.message = fw::message_of(fw::Command::IdentificationSample);
  for (std::size_t k = 0; k < d.signals.size() && k < frame.raw.size(); ++k) {
    frame.raw[k] = d.signals[k].raw;
  }
  return {static_cast<std::uint8_t>(frame.integer(S::sequence)),
          static_cast<std::uint32_t>(frame.integer(S::motor_counts)),
          static_cast<std::uint32_t>(frame.integer(S::load_counts)),
          static_cast<double>(frame.value(S::current_reference))};
}

}  // namespace

LoggedExperiment logged_experiment(const can::DecodedLog& log) {
  LoggedExperiment out;
  out.parameters = can::logged_parameters(log);
  out.experiment = can::logged_identification_set(log);
  for (const auto& f : log.frames) {
    const can::FrameDecoding& d = f.decoding;
    if (d.message == nullptr || d.message->name != "IdentificationSample") {
      continue;
    }
    out.samples.push_back({static_cast<double>(f.logged.time_us) * 1e-6, reading_of(d)});
  }
  return out;
}

double sample_period(const LoggedExperiment& e) {
  if (e.samples.size() < 2) {
    return 0.0;
  }
  std::vector<double> steps;
  steps.reserve(e.samples.size() - 1);
  for (std::size_t k = 1; k < e.samples.size(); ++k) {
    steps.push_back(e.samples[k].first - e.samples[k - 1].first);
  }
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

}  // namespace slimo::identification
