// The figure of an identification (slimo identify --plot FILE): the encoder counts the drive
// measured against the identified model's positions, and the w_1 the drive applied, over the
// experiment; for a two-mass axis both encoders, and beside them the frequency response from
// the current to each encoder, magnitude and phase, measured against the model's. Rendered by
// gnuplot from FILE.plot.csv (and FILE.frf.csv).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "identification/experiment_record.hpp"
#include "identification/frequency_response.hpp"
#include "io/output_paths.hpp"

namespace slimo::identification {

struct IdentificationFigure {
  std::string title;
  // The model's position of each sample, in counts (NaN where none); the load's empty for a
  // rigid axis.
  std::vector<double> model_motor, model_load;
  // Empty: no frequency-response panels.
  std::vector<FrequencyPoint> motor_response, load_response;
  [[nodiscard]] bool two_mass() const { return !model_load.empty(); }
};

// Every file --plot FILE writes: the data, each figure, its script; `two_mass`: the
// frequency response's data too.
[[nodiscard]] std::vector<io::NamedPath> identification_plot_files(
    const std::filesystem::path& path, bool two_mass);

// Throws io::OutputError or std::runtime_error (gnuplot failed).
void write_identification_plot(const std::filesystem::path& path, const ExperimentRecord& r,
                               const IdentificationFigure& figure);

}  // namespace slimo::identification
