#include "design/sensitivity_sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "design/design_error.hpp"

namespace slimo::design {

namespace {

// Relative slack on (HI - LO)/STEP so that 0.006:0.024:0.0001 reaches 0.024.
constexpr double kGridRounding = 1e-9;

// Points evaluated per thread between two hand-overs to the sink (bounds the memory).
constexpr std::size_t kBlockPerThread = 512;

// The other member of T_M + T_L, held constant when one of them varies (thesis 6.11.2).
std::optional<std::string> complement_of(const plant_models::PlantParameters& p,
                                         const std::string& name) {
  if (p.kind != plant_models::PlantKind::TwoMass) {
    return std::nullopt;
  }
  if (name == "T_L") {
    return "T_M";
  }
  if (name == "T_M") {
    return "T_L";
  }
  return std::nullopt;
}

void evaluate_block(const SensitivitySweep& sweep, PointRange block, unsigned threads,
                    std::vector<Roots>& results) {
  results.assign(block.size(), {});
  std::atomic<std::size_t> next{block.first};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (std::size_t p = next++; p < block.last; p = next++) {
      try {
        results[p - block.first] = sweep_poles(sweep, p);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        error = error ? error : std::current_exception();
        next = block.last;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < threads; ++t) {
      pool.emplace_back(work);
    }
    work();
  }
  if (error) {
    std::rethrow_exception(error);
  }
}

}  // namespace

double GridAxis::value(std::size_t i) const {
  const double v = lo + static_cast<double>(i) * step;
  return i + 1 == size && std::abs(v - hi) <= kGridRounding * step ? hi : v;
}

GridAxis make_grid_axis(const std::string& flag, const std::string& name, double lo, double hi,
                        double step) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(step)) {
    throw DesignError(fmt::format("{} {}: LO, HI and STEP must be finite numbers", flag, name));
  }
  if (lo > hi) {
    throw DesignError(fmt::format("{} {}: LO = {} is above HI = {}", flag, name, lo, hi));
  }
  if (!(step > 0.0)) {
    throw DesignError(fmt::format("{} {}: STEP = {} must be > 0", flag, name, step));
  }
  const double intervals = std::floor((hi - lo) / step * (1.0 + kGridRounding) + kGridRounding);
  if (!(intervals < static_cast<double>(kMaxSweepPoints))) {
    throw DesignError(fmt::format("{} {}={}:{}:{} holds more than {} points", flag, name, lo, hi,
                                  step, kMaxSweepPoints));
  }
  return {name, lo, hi, step, static_cast<std::size_t>(intervals) + 1};
}

std::size_t SweepGrid::size() const {
  return (parameter ? parameter->size : 1) * (gain ? gain->size : 1);
}

GridCoordinates SweepGrid::at(std::size_t point) const {
  const std::size_t n_gain = gain ? gain->size : 1;
  GridCoordinates c;
  if (parameter) {
    c.parameter = parameter->value(point / n_gain);
  }
  if (gain) {
    c.scale = gain->value(point % n_gain);
  }
  return c;
}

void check_grid(const SweepGrid& grid) {
  if (!grid.parameter && !grid.gain) {
    throw DesignError("a sweep needs --vary NAME=LO:HI:STEP or --scale-gain K=LO:HI:STEP");
  }
  const double points = static_cast<double>(grid.parameter ? grid.parameter->size : 1) *
                        static_cast<double>(grid.gain ? grid.gain->size : 1);
  if (points > static_cast<double>(kMaxSweepPoints)) {
    throw DesignError(fmt::format("the grid holds {} points, more than {}: split the sweep", points,
                                  kMaxSweepPoints));
  }
}

PointRange shard_range(std::size_t points, const Shard& shard) {
  // floor((I-1)P/N): with P, N <= kMaxSweepPoints the product fits 64 bits.
  const auto bound = [&](std::size_t i) {
    return static_cast<std::size_t>(std::uint64_t{i} * points / shard.count);
  };
  return {bound(shard.index - 1), bound(shard.index)};
}

plant_models::PlantParameters varied_plant(const plant_models::PlantParameters& p,
                                           const std::string& name, double value) {
  plant_models::PlantParameters out = p;
  if (const auto problem = plant_models::set_parameter(out, name, value)) {
    throw DesignError(fmt::format("--vary {} = {}: {}", name, value, *problem));
  }
  if (const auto other = complement_of(p, name)) {
    const double sum = p.T_M + p.T_L;  // thesis 6.11.2: the sum stays constant
    if (plant_models::set_parameter(out, *other, sum - value)) {
      throw DesignError(fmt::format(
          "--vary {} = {:.6g}: {} = (T_M + T_L) - {} = {:.6g} - {:.6g} = {:.6g} must be > 0 "
          "(T_M + T_L is held, thesis 6.11.2)",
          name, value, *other, name, sum, value, sum - value));
    }
  }
  return out;
}

Gains scaled_gains(const Gains& gains, const std::string& name, double factor) {
  Gains out = gains;
  double* scaled = out.find(name);
  if (scaled == nullptr) {
    throw DesignError(fmt::format("the {} design has no gain '{}' (gains: {})",
                                  info(gains.structure).name, name, gains.names()));
  }
  if (scaled != &out.record.k_i) {
    *scaled *= factor;
    return out;
  }
  for (std::size_t i = 0; i < firmware::kGainCount; ++i) {  // thesis 6.11.3, fig. 6.18
    out.record[static_cast<firmware::Gain>(i)] /= factor;
  }
  for (auto& [state, value] : out.states) {
    value /= factor;
  }
  out.record.k_i = factor * gains.record.k_i;
  return out;
}

SensitivitySweep make_sensitivity_sweep(const DesignResult& design, SweepGrid grid) {
  check_grid(grid);
  SensitivitySweep s;
  s.structure = design.request.structure;
  s.plant = design.request.plant;
  s.speed = design.speed_model;
  s.T_E = design.request.T_E;
  s.gains = design.gains;
  if (grid.gain && s.gains.find(grid.gain->name) == nullptr) {
    throw DesignError(fmt::format("--scale-gain: the {} design has no gain '{}' (gains: {})",
                                  info(s.structure).name, grid.gain->name, s.gains.names()));
  }
  if (grid.gain && s.gains.find(grid.gain->name) == &s.gains.record.k_i && !(grid.gain->lo > 0.0)) {
    const GridAxis& g = *grid.gain;
    throw DesignError(fmt::format(
        "--scale-gain {}={}:{}:{}: the factor on k_i must be > 0 over the whole range (the "
        "other gains are divided by it, fig. 6.18); start the range above 0",
        g.name, g.lo, g.hi, g.step));
  }
  if (grid.parameter) {
    // Every parameter's range is an interval and T_M = sum - T_L is monotone: both ends in
    // range put the whole axis in range.
    (void)varied_plant(s.plant, grid.parameter->name, grid.parameter->lo);
    (void)varied_plant(s.plant, grid.parameter->name, grid.parameter->hi);
  }
  s.grid = std::move(grid);
  return s;
}

Roots sweep_poles(const SensitivitySweep& sweep, std::size_t point) {
  const GridCoordinates c = sweep.grid.at(point);
  const plant_models::PlantParameters plant =
      c.parameter ? varied_plant(sweep.plant, sweep.grid.parameter->name, *c.parameter)
                  : sweep.plant;
  const Gains gains =
      c.scale ? scaled_gains(sweep.gains, sweep.grid.gain->name, *c.scale) : sweep.gains;
  const SampledLoop loop = sampled_loop(sweep.structure, plant, sweep.speed, sweep.T_E, gains);
  return to_continuous(eigenvalues(loop.closed_loop()), sweep.T_E);  // F_G = F - h k (4.45a)
}

void run_sweep(const SensitivitySweep& sweep, PointRange range, unsigned jobs,
               const SweepSink& sink, const SweepProgress& progress) {
  const unsigned threads = jobs > 0 ? jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::size_t block = kBlockPerThread * threads;
  std::vector<Roots> results;
  for (std::size_t start = range.first; start < range.last; start += block) {
    const PointRange b{start, std::min(range.last, start + block)};
    evaluate_block(sweep, b, threads, results);
    for (std::size_t i = 0; i < results.size(); ++i) {
      sink(b.first + i, results[i]);
    }
    if (progress) {
      progress(b.last - range.first, range.size());
    }
  }
}

double largest_real_part(const Roots& poles) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& p : poles) {
    m = std::max(m, p.real());
  }
  return m;
}

void SweepSummary::add(std::size_t point, const Roots& poles) {
  ++points;
  const double m = largest_real_part(poles);
  max_re = std::max(max_re, m);
  if (m < 0.0) {
    ++stable;
  } else {
    unstable_runs.add(point);
  }
}

void UnstableRuns::add(std::size_t point) {
  UnstableRun* latest = !last_.empty() ? &last_.back() : first_.empty() ? nullptr : &first_.back();
  if (latest != nullptr && latest->last + 1 == point) {
    latest->last = point;
    return;
  }
  ++count_;
  if (first_.size() < kKeptAtEachEnd) {
    first_.push_back({point, point});
    return;
  }
  last_.push_back({point, point});
  if (last_.size() > kKeptAtEachEnd) {
    last_.pop_front();
  }
}

}  // namespace slimo::design
