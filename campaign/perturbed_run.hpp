// One run of a campaign: the nominal axis and drive, changed by the run's values, run with the
// firmware called directly (sil::run_hybrid), its result as `slimo sil --json` gives it.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "design/design_analysis.hpp"
#include "sil/hybrid_simulation.hpp"

namespace slimo::campaign {

// What a campaign may vary besides the plant's parameters (the names of --set), all per-unit
// as the run's flags are, seconds for the delay.
struct RunParameter {
  std::string_view name;
  std::string_view meaning;
};
[[nodiscard]] std::span<const RunParameter> run_parameters();

// The run every run of the campaign changes, and what a run needs to report on itself.
struct CampaignBase {
  sil::HybridSetup setup;  // the nominal run (the firmware called directly)
  design::Limits limits;   // the set's, for the time-optimal bound
  bool speed_control = false;
  double k_i = 1.0;          // the set's, for the SI units
  std::string units = "pu";  // the results' units: pu or si
  // The duration of a run whose step is varied when none was given (slimo sil's default for
  // that step); empty: every run lasts setup.duration.
  std::function<double(double step)> duration_for_step;
};

// Throws std::runtime_error naming a name that is neither a parameter of the base's plant
// nor one of run_parameters(), and listing both.
void check_names(const CampaignBase& base, const std::vector<std::string>& names);

struct RunOutcome {
  // settled, not_settled, faulted or aborted as slimo sil says; invalid: a value the run
  // cannot take (a negative time constant drawn, a stiction below the Coulomb friction).
  std::string outcome;
  std::string reason;     // invalid: why; aborted: the abort reason; else empty
  nlohmann::json result;  // the run's result in the base's units (null for invalid)
};

// The run with names[i] = values[i]; never throws for a value out of range (the outcome
// says invalid and why).
[[nodiscard]] RunOutcome run_one(const CampaignBase& base, const std::vector<std::string>& names,
                                 const std::vector<double>& values);

}  // namespace slimo::campaign
