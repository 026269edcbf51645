// The figure of an identification (slimo identify --plot FILE): the encoder counts the drive
// measured against the identified model's positions on each fitted run, and the w_1 the
// drive applied, over the experiment; rendered by gnuplot from FILE.plot.csv.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "identification/experiment_record.hpp"
#include "io/output_paths.hpp"

namespace slimo::identification {

// Every file --plot FILE writes: the data, each figure, its script.
[[nodiscard]] std::vector<io::NamedPath> identification_plot_files(
    const std::filesystem::path& path);

// `model_counts`: the model's position of each sample (NaN where none); throws io::OutputError
// or std::runtime_error (gnuplot failed).
void write_identification_plot(const std::filesystem::path& path, const ExperimentRecord& r,
                               const std::vector<double>& model_counts, const std::string& title);

}  // namespace slimo::identification
