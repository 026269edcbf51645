// Sensitivity of the closed loop (thesis 6.11, 6.13): the poles of the sampled loop while one
// plant parameter, or the scale of one gain, runs over a grid and the design stays fixed.
//
// Grid. An axis NAME=LO:HI:STEP holds LO, LO + STEP, ... up to HI inclusive (HI is reached
// when (HI - LO)/STEP is whole within 1e-9). With a parameter axis and a gain axis the grid is
// their product, the gain axis running fastest: point p = i_parameter * n_gain + i_gain.
//
// Shards. Shard I of N holds the contiguous block of points [floor((I-1)P/N), floor(IP/N)):
// the N shards cover the P points exactly once, in order.
#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "design/controller_design.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::design {

// The largest grid a sweep accepts (shards included: the limit is on the whole grid).
inline constexpr std::size_t kMaxSweepPoints = 10'000'000;

struct GridAxis {
  std::string name;
  double lo = 0.0, hi = 0.0, step = 0.0;
  std::size_t size = 0;
  [[nodiscard]] double value(std::size_t i) const;
};

// Throws DesignError naming `flag` when LO > HI, STEP <= 0, a bound is not finite or the axis
// holds more than kMaxSweepPoints values.
[[nodiscard]] GridAxis make_grid_axis(const std::string& flag, const std::string& name, double lo,
                                      double hi, double step);

// What a grid point stands for.
struct GridCoordinates {
  std::optional<double> parameter;  // the plant parameter's value
  std::optional<double> scale;      // the factor on the gain
};

struct SweepGrid {
  std::optional<GridAxis> parameter;  // --vary: a plant parameter
  std::optional<GridAxis> gain;       // --scale-gain: a factor on one gain
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] GridCoordinates at(std::size_t point) const;
};

// Throws DesignError when the grid is empty (no axis) or the product exceeds kMaxSweepPoints.
void check_grid(const SweepGrid& grid);

struct Shard {
  std::size_t index = 1;  // 1-based
  std::size_t count = 1;  // at most kMaxSweepPoints
};
struct PointRange {
  std::size_t first = 0, last = 0;  // [first, last)
  [[nodiscard]] std::size_t size() const { return last - first; }
};
[[nodiscard]] PointRange shard_range(std::size_t points, const Shard& shard);

// A design held fixed and the grid its loop is evaluated on.
struct SensitivitySweep {
  Structure structure = Structure::PositionIntegrator;
  plant_models::PlantParameters plant;  // the nominal plant the design was made for
  SpeedModel speed = SpeedModel::Ideal;
  double T_E = 0.0;
  Gains gains;
  SweepGrid grid;
};

// The sweep of a design; throws DesignError when an axis names an unknown parameter or gain
// (naming the known ones) or a parameter value of the grid is out of range.
[[nodiscard]] SensitivitySweep make_sensitivity_sweep(const DesignResult& design, SweepGrid grid);

// The plant at a parameter value; T_M or T_L of the two-mass plant moves with T_M + T_L held
// (thesis 6.11.2, fig. 6.12: T_M = 278 ms - T_L). Throws DesignError when out of range.
[[nodiscard]] plant_models::PlantParameters varied_plant(const plant_models::PlantParameters& p,
                                                         const std::string& name, double value);

// The gains with one scaled; scaling k_i scales every other gain by its inverse, since k_i is
// the factor from w_1 to i = w_1/k_i in sliding mode (thesis 6.11.3, fig. 6.18).
[[nodiscard]] Gains scaled_gains(const Gains& gains, const std::string& name, double factor);

// The closed-loop poles at one point, s = ln z / T_E in rad/s, sorted (4.45a).
[[nodiscard]] Roots sweep_poles(const SensitivitySweep& sweep, std::size_t point);

// Evaluates the points of `range` on `jobs` threads (0: every core) and hands them to `sink`
// in point order, whatever the number of threads. `progress(done, total)` is called from the
// calling thread between blocks of points.
using SweepSink = std::function<void(std::size_t point, const Roots& poles)>;
using SweepProgress = std::function<void(std::size_t done, std::size_t total)>;
void run_sweep(const SensitivitySweep& sweep, PointRange range, unsigned jobs,
               const SweepSink& sink, const SweepProgress& progress = {});

// Stability along the grid: a point is stable when every pole has re < 0 (|z| < 1).
struct UnstableRun {
  std::size_t first = 0, last = 0;  // points, inclusive
};
// The runs of unstable points in point order, bounded: a 2-D grid of 10^7 points can hold
// millions of runs, and a summary lists the first and the last few of them with their count.
class UnstableRuns {
 public:
  static constexpr std::size_t kKeptAtEachEnd = 5;
  void add(std::size_t point);  // points in increasing order
  [[nodiscard]] std::size_t count() const { return count_; }
  [[nodiscard]] const std::vector<UnstableRun>& first() const { return first_; }
  // The last runs that are not among first(), in point order (empty until first() is full).
  [[nodiscard]] const std::deque<UnstableRun>& last() const { return last_; }
  [[nodiscard]] std::size_t omitted() const { return count_ - first_.size() - last_.size(); }

 private:
  std::size_t count_ = 0;
  std::vector<UnstableRun> first_;
  std::deque<UnstableRun> last_;
};

struct SweepSummary {
  std::size_t points = 0, stable = 0;
  double max_re = -std::numeric_limits<double>::infinity();  // over all points
  UnstableRuns unstable_runs;
  void add(std::size_t point, const Roots& poles);
};
[[nodiscard]] double largest_real_part(const Roots& poles);

}  // namespace slimo::design
