// What a campaign found, from its table's rows (so that a merge of shards says exactly what
// one process would): how many runs ended how, the quantiles of each metric, the worst runs
// with their parameters, and each run's value of one metric for the figure.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace slimo::campaign {

// One row of the table, read back.
struct CampaignRow {
  std::size_t run = 0;
  std::vector<double> values;                  // the varied parameters
  std::string outcome;                         // settled, not_settled, faulted, aborted, invalid
  std::string fault;                           // the first fault latched, if any
  std::vector<std::optional<double>> metrics;  // in the order of the table's metric columns
  std::string reason;                          // invalid or aborted: why
};

// The outcomes, in the order a summary counts them.
inline constexpr const char* kOutcomes[] = {"settled", "not_settled", "faulted", "aborted",
                                            "invalid"};

// How many worst runs a summary lists.
inline constexpr std::size_t kWorstRuns = 5;

class CampaignSummary {
 public:
  // `metrics`: the metric columns' names; `ranking`: the index of the metric whose largest
  // values are the worst among settled runs (the in-position time); `figure`: the metric
  // each run's value is kept of, for the figure (the same by default).
  CampaignSummary(std::vector<std::string> names, std::vector<std::string> metrics,
                  std::size_t ranking, std::size_t figure, std::size_t runs);
  void add(const CampaignRow& row);

  [[nodiscard]] std::size_t runs() const { return rows_; }
  [[nodiscard]] std::size_t count(const std::string& outcome) const;
  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] std::string to_text() const;
  // The figure's metric of each run (NaN where the run has none).
  [[nodiscard]] const std::vector<double>& figure_values() const { return figure_values_; }
  [[nodiscard]] const std::string& figure_metric() const { return metrics_[figure_]; }

 private:
  [[nodiscard]] bool worse(const CampaignRow& a, const CampaignRow& b) const;
  [[nodiscard]] std::string describe(const CampaignRow& r) const;

  std::vector<std::string> names_, metrics_;
  std::size_t ranking_ = 0, figure_ = 0, rows_ = 0;
  std::vector<std::size_t> counts_;
  std::vector<std::vector<double>> present_;  // each metric's values, where reached
  std::vector<CampaignRow> worst_;            // worst first
  std::vector<double> figure_values_;
};

// The quantile q of sorted values (linear between order statistics, as numpy's default).
[[nodiscard]] double quantile(const std::vector<double>& sorted, double q);

}  // namespace slimo::campaign
