#include "cli/sweep_options.hpp"

#include <cmath>

#include <fmt/format.h>

#include "cli/numbers.hpp"
#include "design/design_error.hpp"

namespace slimo::cli {

namespace {

// A whole number >= 1 for the shard flag.
std::size_t parse_count(const std::string& text, const std::string& what) {
  const double v = parse_number(text, what);
  if (v != std::floor(v) || v < 1 || v > static_cast<double>(design::kMaxSweepPoints)) {
    throw design::DesignError(fmt::format("{}: '{}' is not a whole number from 1 to {}", what, text,
                                          design::kMaxSweepPoints));
  }
  return static_cast<std::size_t>(v);
}

}  // namespace

std::optional<design::GridAxis> parse_grid_axis(const std::string& text, const std::string& flag) {
  if (text.empty()) {
    return std::nullopt;
  }
  const std::size_t eq = text.find('=');
  const std::size_t colon1 = text.find(':', eq);
  const std::size_t colon2 = text.find(':', colon1 + 1);
  if (eq == 0 || eq == std::string::npos || colon1 == std::string::npos ||
      colon2 == std::string::npos || text.find(':', colon2 + 1) != std::string::npos) {
    throw design::DesignError(
        fmt::format("{} '{}': expected NAME=LO:HI:STEP (e.g. T_L=0.006:0.024:0.0001)", flag, text));
  }
  const std::string name = text.substr(0, eq);
  const auto number = [&](std::size_t from, std::size_t to, const char* what) {
    return parse_number(text.substr(from, to - from), fmt::format("{} {} {}", flag, name, what));
  };
  return design::make_grid_axis(flag, name, number(eq + 1, colon1, "LO"),
                                number(colon1 + 1, colon2, "HI"),
                                number(colon2 + 1, text.size(), "STEP"));
}

CLI::Validator shard_tables_check() {
  return {[](const std::string& text) {
            return text.starts_with("-")
                       ? fmt::format(
                             "'{}' is a flag, not a shard table: name the tables right "
                             "after --merge (--merge A.csv B.csv --out M.csv)",
                             text)
                       : std::string();
          },
          ""};
}

design::Shard parse_shard(const std::string& text) {
  if (text.empty()) {
    return {};
  }
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) {
    throw design::DesignError(fmt::format("--shard '{}': expected I/N (e.g. 3/8)", text));
  }
  const design::Shard s{parse_count(text.substr(0, slash), "--shard I"),
                        parse_count(text.substr(slash + 1), "--shard N")};
  if (s.index > s.count) {
    throw design::DesignError(
        fmt::format("--shard {}: I = {} is above N = {}", text, s.index, s.count));
  }
  return s;
}

}  // namespace slimo::cli
