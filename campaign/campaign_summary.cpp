#include "campaign/campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include <fmt/format.h>

namespace slimo::campaign {

namespace {

constexpr double kQuantiles[] = {0.0, 0.05, 0.5, 0.95, 1.0};
constexpr const char* kQuantileNames[] = {"min", "p05", "median", "p95", "max"};

std::size_t outcome_index(const std::string& outcome) {
  const auto at = std::ranges::find_if(kOutcomes, [&](const char* o) { return outcome == o; });
  return static_cast<std::size_t>(std::distance(std::begin(kOutcomes), at));
}

// The worse the outcome, the higher: invalid, faulted or aborted, then not settled.
int severity(const std::string& outcome) {
  return outcome == "settled" ? 0 : outcome == "not_settled" ? 1 : 2;
}

nlohmann::json number_or_null(std::optional<double> v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (at - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

CampaignSummary::CampaignSummary(std::vector<std::string> names, std::vector<std::string> metrics,
                                 std::size_t ranking, std::size_t figure, std::size_t runs)
    : names_(std::move(names)),
      metrics_(std::move(metrics)),
      ranking_(ranking),
      figure_(figure),
      counts_(std::size(kOutcomes) + 1, 0),
      present_(metrics_.size()),
      figure_values_(runs, std::numeric_limits<double>::quiet_NaN()) {}

bool CampaignSummary::worse(const CampaignRow& a, const CampaignRow& b) const {
  if (severity(a.outcome) != severity(b.outcome)) {
    return severity(a.outcome) > severity(b.outcome);
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double ta = a.metrics[ranking_].value_or(inf), tb = b.metrics[ranking_].value_or(inf);
  return ta != tb ? ta > tb : a.run < b.run;
}

void CampaignSummary::add(const CampaignRow& row) {
  ++rows_;
  ++counts_[outcome_index(row.outcome)];
  for (std::size_t m = 0; m < metrics_.size(); ++m) {
    if (row.metrics[m]) {
      present_[m].push_back(*row.metrics[m]);
    }
  }
  if (row.run < figure_values_.size() && row.metrics[figure_]) {
    figure_values_[row.run] = *row.metrics[figure_];
  }
  const auto at = std::ranges::find_if(worst_, [&](const CampaignRow& w) { return worse(row, w); });
  if (static_cast<std::size_t>(std::distance(worst_.begin(), at)) < kWorstRuns) {
    worst_.insert(at, row);
    if (worst_.size() > kWorstRuns) {
      worst_.pop_back();
    }
  }
}

std::size_t CampaignSummary::count(const std::string& outcome) const {
  return counts_[outcome_index(outcome)];
}

nlohmann::json CampaignSummary::to_json() const {
  nlohmann::json outcomes = nlohmann::json::object();
  for (const char* o : kOutcomes) {
    outcomes[o] = count(o);
  }
  nlohmann::json quantiles = nlohmann::json::object();
  for (std::size_t m = 0; m < metrics_.size(); ++m) {
    std::vector<double> sorted = present_[m];
    std::ranges::sort(sorted);
    nlohmann::json q = {{"runs", sorted.size()}};
    for (std::size_t k = 0; k < std::size(kQuantiles); ++k) {
      q[kQuantileNames[k]] = sorted.empty() ? nlohmann::json(nullptr)
                                            : nlohmann::json(quantile(sorted, kQuantiles[k]));
    }
    quantiles[metrics_[m]] = q;
  }
  nlohmann::json worst = nlohmann::json::array();
  for (const CampaignRow& r : worst_) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t i = 0; i < names_.size(); ++i) {
      values[names_[i]] = r.values[i];
    }
    nlohmann::json w = {{"run", r.run},
                        {"parameters", values},
                        {"outcome", r.outcome},
                        {metrics_[ranking_], number_or_null(r.metrics[ranking_])}};
    if (!r.fault.empty()) {
      w["fault"] = r.fault;
    }
    if (!r.reason.empty()) {
      w["reason"] = r.reason;
    }
    worst.push_back(w);
  }
  const double share =
      rows_ == 0 ? 0.0 : static_cast<double>(count("settled")) / static_cast<double>(rows_);
  return {{"runs", rows_},
          {"outcomes", outcomes},
          {"share_settled", share},
          {"quantiles", quantiles},
          {"worst_runs", worst}};
}

std::string CampaignSummary::describe(const CampaignRow& r) const {
  std::string values;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    values += fmt::format("{}{} = {:.6g}", i == 0 ? "" : ", ", names_[i], r.values[i]);
  }
  const auto& ranked = r.metrics[ranking_];
  std::string text = fmt::format("run {} ({}): {}", r.run, values, r.outcome);
  if (!r.fault.empty()) {
    text += fmt::format(" ({})", r.fault);
  }
  text += ranked ? fmt::format(", {} {:.6g}", metrics_[ranking_], *ranked)
                 : fmt::format(", no {}", metrics_[ranking_]);
  return r.reason.empty() ? text : text + ": " + r.reason;
}

std::string CampaignSummary::to_text() const {
  std::string text = fmt::format(
      "  {} runs: settled {} ({:.1f} %)", rows_, count("settled"),
      rows_ == 0 ? 0.0
                 : 100.0 * static_cast<double>(count("settled")) / static_cast<double>(rows_));
  for (const char* o : kOutcomes) {
    if (std::string(o) != "settled") {
      text += fmt::format(", {} {}", o, count(o));
    }
  }
  text += "\n";
  for (std::size_t m = 0; m < metrics_.size(); ++m) {
    std::vector<double> sorted = present_[m];
    if (sorted.empty()) {
      continue;
    }
    std::ranges::sort(sorted);
    text += fmt::format("  {:<28} {:>6} runs:", metrics_[m], sorted.size());
    for (std::size_t k = 0; k < std::size(kQuantiles); ++k) {
      text += fmt::format(" {} {:.4g}", kQuantileNames[k], quantile(sorted, kQuantiles[k]));
    }
    text += "\n";
  }
  for (const CampaignRow& r : worst_) {
    text += "  worst: " + describe(r) + "\n";
  }
  return text;
}

}  // namespace slimo::campaign
