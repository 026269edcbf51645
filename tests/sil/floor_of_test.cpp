// floor_of is std::floor, bit for bit: integers and their neighbours one ulp away, fractions
// of both signs, both zeros, the edge of exact truncation (2^52, 2^63), inf and nan.
#include "sil/floor_of.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace slimo {
namespace {

TEST(FloorOf, IsStdFloorBitForBit) {
  std::vector<double> values{0.0,
                             -0.0,
                             0.5,
                             -0.5,
                             0.37,
                             -2.75,
                             0x1p52,
                             -0x1p52,
                             0x1p52 - 0.5,
                             -(0x1p52 - 0.5),
                             0x1p63,
                             -0x1p63,
                             1e300,
                             -1e300,
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
  for (const double n : {1.0, 2.0, 3.0, 1440.0, 1e6, 123456789.0, 0x1p40}) {
    for (const double v : {n, -n}) {
      values.push_back(v);
      values.push_back(std::nextafter(v, 0.0));
      values.push_back(std::nextafter(v, 2.0 * v));
    }
  }
  for (const double x : values) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(sil::floor_of(x)),
              std::bit_cast<std::uint64_t>(std::floor(x)))
        << x;
  }
  EXPECT_TRUE(std::isnan(sil::floor_of(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace slimo
