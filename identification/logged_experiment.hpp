// An identification experiment as a bench recorded it: the drive's IdentificationSample frames,
// the parameter set it ran and the experiment it was given, from a candump log (can/log_decoder.hpp
// decodes it by the built-in definitions for the drive's node).
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "can/log_decoder.hpp"
#include "firmware/parameter_set.hpp"
#include "sil/controller_link.hpp"

namespace slimo::identification {

struct LoggedExperiment {
  std::vector<std::pair<double, sil::IdentificationReading>> samples;  // (t [s], reading)
  std::optional<firmware::ParameterSet> parameters;       // the set the log's preamble wrote
  std::optional<firmware::IdentificationSet> experiment;  // the experiment the host downloaded
};

// The drive's samples in the log's order and the set it ran. Frames of other nodes and other
// messages are passed over; lines the reader rejected are the log's (DecodedLog counts them).
[[nodiscard]] LoggedExperiment logged_experiment(const can::DecodedLog& log);

// The time between the log's samples, the median of their steps [s]; 0 for fewer than two.
[[nodiscard]] double sample_period(const LoggedExperiment& e);

}  // namespace slimo::identification
