// Comparisons with the values the thesis publishes, each with its stated tolerance.
#pragma once

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace slimo::testing {

// |actual - expected| <= relative * |expected|
inline ::testing::AssertionResult near_relative(double actual, double expected, double relative) {
  const double error = std::abs(actual - expected);
  if (error <= relative * std::abs(expected)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << actual << " differs from " << expected << " by " << error / std::abs(expected) * 100
         << " % (allowed " << relative * 100 << " %)";
}

// Every expected pole has a computed pole within `relative` of |expected| (or `absolute`).
inline ::testing::AssertionResult contains_poles(const std::vector<std::complex<double>>& actual,
                                                 const std::vector<std::complex<double>>& expected,
                                                 double relative, double absolute = 0.0) {
  for (const auto& e : expected) {
    double best = INFINITY;
    for (const auto& a : actual) {
      best = std::min(best, std::abs(a - e));
    }
    if (best > std::max(relative * std::abs(e), absolute)) {
      auto failure = ::testing::AssertionFailure();
      failure << "pole " << e.real() << (e.imag() < 0 ? "-" : "+") << std::abs(e.imag())
              << "j not found within " << relative * 100 << " %; poles:";
      for (const auto& a : actual) {
        failure << " " << a.real() << (a.imag() < 0 ? "-" : "+") << std::abs(a.imag()) << "j";
      }
      return failure;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace slimo::testing
