#include "identification/logged_experiment.hpp"

#include <algorithm>
#include <string_view>

#include "firmware/protocol/protocol_tables.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace slimo::identification {

namespace {

namespace fw = firmware::protocol;

// The frame of command c as the firmware's codec reads it (its float arithmetic: the same
// values as a SIL run's over the bus).
fw::DecodedFrame firmware_frame(const can::FrameDecoding& d, fw::Command c) {
  fw::DecodedFrame frame;
  frame.message = fw::message_of(c);
  for (std::size_t k = 0; k < d.signals.size() && k < frame.raw.size(); ++k) {
    frame.raw[k] = d.signals[k].raw;
  }
  return frame;
}

}  // namespace

LoggedExperiment logged_experiment(const can::DecodedLog& log) {
  LoggedExperiment out;
  out.parameters = can::logged_parameters(log);
  out.experiment = can::logged_identification_set(log);
  for (const auto& f : log.frames) {
    const can::FrameDecoding& d = f.decoding;
    if (d.message == nullptr) {
      continue;
    }
    if (d.message->name == "IdentificationSample") {
      out.samples.push_back(
          {static_cast<double>(f.logged.time_us) * 1e-6,
           sil::identification_reading(firmware_frame(d, fw::Command::IdentificationSample))});
    } else if (d.message->name == "IdentificationCurrent" && !out.samples.empty()) {
      (void)sil::attach_current(out.samples.back().second,
                                firmware_frame(d, fw::Command::IdentificationCurrent));
    }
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
