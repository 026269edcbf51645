// What a robustness campaign varies, and the values each of its runs takes.
//
// Runs. The grid is the product of the --vary axes (the last one fastest); at each grid point
// --samples runs draw the --draw parameters (one run a point without draws). Run k is grid
// point k / samples, draw k % samples; a campaign of grid points P holds P * samples runs.
//
// Draws are counter-based: the value of draw d in run k is a function of (seed, k, d) alone
// (splitmix64 of the three, then the distribution's inverse), so that a thread, a shard or a
// node of a cluster computes the same number as a single process does, in any order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "design/sensitivity_sweep.hpp"

namespace slimo::campaign {

// The most runs one campaign holds (shards included): its summary keeps a few numbers a run.
inline constexpr std::size_t kMaxRuns = 1'000'000;

enum class Distribution { Normal, Uniform, Lognormal };
// "normal", "uniform" or "lognormal", as --draw writes it.
[[nodiscard]] const char* distribution_name(Distribution d);

// NAME=normal:MEAN:SD, NAME=uniform:LO:HI or NAME=lognormal:MEDIAN:SIGMA (the value is
// MEDIAN exp(SIGMA z), z standard normal: SIGMA is the standard deviation of its logarithm).
struct Draw {
  std::string name;
  Distribution kind = Distribution::Uniform;
  double a = 0.0, b = 0.0;                 // MEAN, SD; LO, HI; MEDIAN, SIGMA
  [[nodiscard]] std::string text() const;  // as the flag is written
};

struct CampaignPlan {
  std::vector<design::GridAxis> grid;
  std::vector<Draw> draws;
  std::size_t samples = 1;
  std::uint64_t seed = 1;

  [[nodiscard]] std::size_t grid_points() const;
  [[nodiscard]] std::size_t runs() const;
  // The varied parameters: the grid's axes, then the draws.
  [[nodiscard]] std::vector<std::string> names() const;
  // Run k's values, in the order of names().
  [[nodiscard]] std::vector<double> values(std::size_t run) const;
  // Run k's index on grid axis `axis`.
  [[nodiscard]] std::size_t grid_index(std::size_t run, std::size_t axis) const;
};

// Throws std::runtime_error naming the flag: an unknown distribution, a bad number, SD or
// SIGMA < 0, LO > HI.
[[nodiscard]] Draw parse_draw(const std::string& text);

// Throws std::runtime_error: a name varied twice, no axis and no draw, draws without
// --samples > 1 meaning or samples without draws, more than kMaxRuns runs.
void check_plan(const CampaignPlan& plan);

// The uniform number in (0, 1) of (seed, run, stream): splitmix64 of the three.
[[nodiscard]] double uniform_open(std::uint64_t seed, std::uint64_t run, std::uint64_t stream);

// The standard normal quantile (Acklam's rational approximation refined by one Halley step:
// within 1e-15 relative over (0, 1)), so that a draw needs one uniform number.
[[nodiscard]] double normal_quantile(double p);

}  // namespace slimo::campaign
