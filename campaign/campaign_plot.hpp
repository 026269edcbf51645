// The figure of a campaign (gnuplot): over two grid axes, a heat map of one metric (the
// worst value over the other axes and the draws at each cell); otherwise the metric's
// histogram beside its empirical distribution function.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "campaign/campaign_plan.hpp"
#include "io/output_paths.hpp"

namespace slimo::campaign {

// `values`: each run's metric (NaN where the run has none). Throws std::runtime_error when
// gnuplot fails, io::OutputError when a file cannot be written.
void write_campaign_plot(const std::filesystem::path& path, const CampaignPlan& plan,
                         const std::vector<double>& values, const std::string& metric,
                         const std::string& title);

// Every file write_campaign_plot writes for `path` (its data, the figures and scripts).
[[nodiscard]] std::vector<io::NamedPath> campaign_plot_files(const std::filesystem::path& path);

}  // namespace slimo::campaign
