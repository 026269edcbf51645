// The design as a JSON object (slimo design --json) and as a readable report.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"

namespace slimo::design {

// Poles as [[re, im], ...]; an infinite real part (z = 0) is written as null.
[[nodiscard]] nlohmann::json poles_json(const Roots& poles);

[[nodiscard]] nlohmann::json design_json(const DesignResult& d, const DesignAnalysis& a,
                                         const Limits& limits);
[[nodiscard]] std::string design_text(const DesignResult& d, const DesignAnalysis& a,
                                      const Limits& limits);

}  // namespace slimo::design
