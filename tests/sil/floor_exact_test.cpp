// floor_exact is std::floor wherever a run uses it: every sign, fraction and magnitude, the
// edges of the integer conversion, infinities and not-a-number.
#include "sil/floor_exact.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace slimo {
namespace {

TEST(FloorExact, IsStdFloorEverywhere) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v :
       {0.0, 0.25, 0.5, 0.999999999, 1.0, 1.5, 2.0, 25.0 * 1440.0 + 0.3, 1e15 + 0.5, 0x1p52 - 0.5,
        0x1p52, 0x1p52 + 1.0, 0x1p53, 1e300, inf, std::nextafter(1.0, 0.0),
        std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max()}) {
    for (const double signed_v : {v, -v}) {
      EXPECT_EQ(sil::floor_exact(signed_v), std::floor(signed_v)) << signed_v;
    }
  }
  for (int k = -20000; k <= 20000; ++k) {  // a sweep through whole numbers and between them
    const double v = k * 0.0137;
    ASSERT_EQ(sil::floor_exact(v), std::floor(v)) << v;
  }
  EXPECT_TRUE(std::isnan(sil::floor_exact(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace slimo
