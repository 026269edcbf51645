// A command's JSON result per-unit and with --units si, for the tests of the SI output.
#pragma once

#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_slimo.hpp"

namespace slimo::testing {

// The JSON results of `command --json`, per-unit and with --units si, each saying its units.
inline std::pair<nlohmann::json, nlohmann::json> per_unit_and_si(const std::string& command) {
  const auto pu = run_slimo(command + " --json");
  const auto si = run_slimo(command + " --json --units si");
  EXPECT_EQ(pu.status, 0) << pu.err;
  EXPECT_EQ(si.status, 0) << si.err;
  auto p = pu.json();
  auto s = si.json();
  EXPECT_EQ(p["units"], "pu");
  EXPECT_EQ(s["units"], "si");
  return {std::move(p), std::move(s)};
}

}  // namespace slimo::testing
