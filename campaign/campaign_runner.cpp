#include "campaign/campaign_runner.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

#include "campaign/campaign_table.hpp"

namespace slimo::campaign {

namespace {

// Runs a thread takes at a time in a block: enough that a block's end rarely waits long on
// its slowest run, few enough that progress and the file follow closely.
constexpr std::size_t kRunsPerThreadInBlock = 16;

}  // namespace

unsigned thread_count(unsigned jobs) {
  return jobs > 0 ? jobs : std::max(1U, std::thread::hardware_concurrency());
}

void run_campaign(const CampaignBase& base, const CampaignPlan& plan,
                  const std::vector<std::string>& metrics, design::PointRange range, unsigned jobs,
                  const std::function<void(std::size_t, const std::string&)>& row,
                  const std::function<void(std::size_t, std::size_t)>& progress) {
  const unsigned threads = thread_count(jobs);
  const std::vector<std::string> names = plan.names();
  const std::size_t block = threads * kRunsPerThreadInBlock;
  std::vector<std::string> rows(block);
  for (std::size_t first = range.first; first < range.last; first += block) {
    const std::size_t count = std::min(block, range.last - first);
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::atomic<bool> failed{false};
    const auto work = [&] {
      for (std::size_t k = next++; k < count && !failed; k = next++) {
        try {
          const std::size_t run = first + k;
          const std::vector<double> values = plan.values(run);
          rows[k] = format_row(run, values, run_one(base, names, values), metrics);
        } catch (...) {
          if (!failed.exchange(true)) {
            failure = std::current_exception();
          }
        }
      }
    };
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < std::min<std::size_t>(threads, count); ++t) {
      pool.emplace_back(work);
    }
    work();
    pool.clear();  // joins
    if (failure) {
      std::rethrow_exception(failure);
    }
    for (std::size_t k = 0; k < count; ++k) {
      row(first + k, rows[k]);
    }
    progress(first + count - range.first, range.size());
  }
}

}  // namespace slimo::campaign
