#include "campaign/campaign_plan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "plant_models/finite_number.hpp"

namespace slimo::campaign {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

constexpr const char* kDrawForm =
    "expected NAME=normal:MEAN:SD, NAME=uniform:LO:HI or NAME=lognormal:MEDIAN:SIGMA";

double draw_number(const std::string& text, const std::string& flag, const char* what) {
  const auto v = plant_models::finite_number(text);
  if (!v) {
    throw std::runtime_error(
        fmt::format("--draw {}: {} '{}' is not a finite number", flag, what, text));
  }
  return *v;
}

double drawn(const Draw& d, double u) {
  switch (d.kind) {
    case Distribution::Uniform:
      return d.a + (d.b - d.a) * u;
    case Distribution::Normal:
      return d.a + d.b * normal_quantile(u);
    case Distribution::Lognormal:
      return d.a * std::exp(d.b * normal_quantile(u));
  }
  return d.a;
}

}  // namespace

const char* distribution_name(Distribution d) {
  constexpr const char* kNames[] = {"normal", "uniform", "lognormal"};
  return kNames[static_cast<int>(d)];
}

std::string Draw::text() const {
  return fmt::format("{}={}:{:.17g}:{:.17g}", name, distribution_name(kind), a, b);
}

std::size_t CampaignPlan::grid_points() const {
  std::size_t n = 1;
  for (const auto& axis : grid) {
    n *= axis.size;
  }
  return n;
}

std::size_t CampaignPlan::runs() const {
  return grid_points() * samples;
}

std::vector<std::string> CampaignPlan::names() const {
  std::vector<std::string> n;
  for (const auto& axis : grid) {
    n.push_back(axis.name);
  }
  for (const auto& d : draws) {
    n.push_back(d.name);
  }
  return n;
}

std::size_t CampaignPlan::grid_index(std::size_t run, std::size_t axis) const {
  std::size_t point = run / samples;
  for (std::size_t a = grid.size(); a-- > axis + 1;) {
    point /= grid[a].size;
  }
  return point % grid[axis].size;
}

std::vector<double> CampaignPlan::values(std::size_t run) const {
  std::vector<double> v;
  v.reserve(grid.size() + draws.size());
  for (std::size_t a = 0; a < grid.size(); ++a) {
    v.push_back(grid[a].value(grid_index(run, a)));
  }
  for (std::size_t d = 0; d < draws.size(); ++d) {
    v.push_back(drawn(draws[d], uniform_open(seed, run, d)));
  }
  return v;
}

Draw parse_draw(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == 0 || eq == std::string::npos) {
    throw std::runtime_error(fmt::format("--draw '{}': {}", text, kDrawForm));
  }
  Draw d;
  d.name = text.substr(0, eq);
  std::vector<std::string> parts;
  for (std::size_t start = eq + 1;;) {
    const std::size_t colon = text.find(':', start);
    parts.push_back(text.substr(start, colon - start));
    if (colon == std::string::npos) {
      break;
    }
    start = colon + 1;
  }
  if (parts.size() != 3) {
    throw std::runtime_error(fmt::format("--draw '{}': {}", text, kDrawForm));
  }
  if (parts[0] == "normal") {
    d.kind = Distribution::Normal;
  } else if (parts[0] == "uniform") {
    d.kind = Distribution::Uniform;
  } else if (parts[0] == "lognormal") {
    d.kind = Distribution::Lognormal;
  } else {
    throw std::runtime_error(
        fmt::format("--draw '{}': the distribution '{}' is none of normal, uniform, lognormal",
                    text, parts[0]));
  }
  const bool uniform = d.kind == Distribution::Uniform;
  d.a = draw_number(parts[1], d.name,
                    uniform                          ? "LO"
                    : d.kind == Distribution::Normal ? "MEAN"
                                                     : "MEDIAN");
  d.b = draw_number(parts[2], d.name,
                    uniform                          ? "HI"
                    : d.kind == Distribution::Normal ? "SD"
                                                     : "SIGMA");
  if (uniform && d.a > d.b) {
    throw std::runtime_error(fmt::format("--draw '{}': LO is above HI", text));
  }
  if (!uniform && d.b < 0.0) {
    throw std::runtime_error(fmt::format("--draw '{}': {} must be >= 0", text,
                                         d.kind == Distribution::Normal ? "SD" : "SIGMA"));
  }
  if (d.kind == Distribution::Lognormal && !(d.a > 0.0)) {
    throw std::runtime_error(fmt::format("--draw '{}': a lognormal's MEDIAN must be > 0", text));
  }
  return d;
}

void check_plan(const CampaignPlan& plan) {
  if (plan.grid.empty() && plan.draws.empty()) {
    throw std::runtime_error(
        "a campaign varies something: give --vary NAME=LO:HI:STEP and/or --draw NAME=... with "
        "--samples N");
  }
  if (!plan.draws.empty() && plan.samples < 1) {
    throw std::runtime_error("--samples must be >= 1");
  }
  if (plan.draws.empty() && plan.samples != 1) {
    throw std::runtime_error(fmt::format(
        "--samples {}: the samples are draws, and no --draw is given (a grid point runs once)",
        plan.samples));
  }
  const std::vector<std::string> names = plan.names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(names.begin() + static_cast<std::ptrdiff_t>(i) + 1, names.end(), names[i]) !=
        names.end()) {
      throw std::runtime_error(
          fmt::format("{} is varied twice (--vary and --draw name each parameter once)", names[i]));
    }
  }
  double runs = static_cast<double>(plan.samples);
  for (const auto& axis : plan.grid) {
    runs *= static_cast<double>(axis.size);
  }
  if (runs > static_cast<double>(kMaxRuns)) {
    throw std::runtime_error(
        fmt::format("{:.0f} runs: a campaign holds at most {} (split it into several campaigns)",
                    runs, kMaxRuns));
  }
}

double uniform_open(std::uint64_t seed, std::uint64_t run, std::uint64_t stream) {
  const std::uint64_t bits = splitmix64(splitmix64(splitmix64(seed) ^ run) ^ stream);
  // 53 bits, centred in their interval: never 0 nor 1.
  return (static_cast<double>(bits >> 11U) + 0.5) * 0x1.0p-53;
}

double normal_quantile(double p) {
  // Acklam's coefficients.
  constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                          1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                          6.680131188771972e+01, -1.328068155288572e+01};
  constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                          -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                          3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x = 0.0;
  if (p < kLow || p > 1.0 - kLow) {
    const double q = std::sqrt(-2.0 * std::log(p < kLow ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    x = p < kLow ? x : -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // One Halley step on Phi(x) - p.
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

}  // namespace slimo::campaign
