// The runs of a campaign on every core: blocks of runs in parallel, each row handed on in
// run order, whatever the number of threads.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "campaign/campaign_plan.hpp"
#include "campaign/perturbed_run.hpp"
#include "design/sensitivity_sweep.hpp"

namespace slimo::campaign {

// Runs [range.first, range.last) of `plan` on `base` with `jobs` threads (0: every core);
// `row` gets each run's row (format_row) in run order; `progress(done, total)` is called
// from this thread after each block.
void run_campaign(const CampaignBase& base, const CampaignPlan& plan,
                  const std::vector<std::string>& metrics, design::PointRange range, unsigned jobs,
                  const std::function<void(std::size_t run, const std::string&)>& row,
                  const std::function<void(std::size_t done, std::size_t total)>& progress);

// The threads `jobs` stands for: itself, or every core for 0.
[[nodiscard]] unsigned thread_count(unsigned jobs);

}  // namespace slimo::campaign
