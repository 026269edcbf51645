#include "design/pole_list.hpp"

#include <gtest/gtest.h>

#include "design/design_error.hpp"

namespace slimo::design {
namespace {

TEST(PoleList, RealAndComplexPolesWithImpliedConjugates) {
  const Roots r = parse_pole_list("-53.333,-53.333+53.333j");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], Complex(-53.333, -53.333));
  EXPECT_EQ(r[1], Complex(-53.333, 0));
  EXPECT_EQ(r[2], Complex(-53.333, 53.333));
}

TEST(PoleList, AcceptedSpellings) {
  for (const char* text : {"-80+80j", "-80-80j", "-80+j80", "-80 + 80i", "-80+80*j", "-8e1+8e1j"}) {
    const Roots r = parse_pole_list(text);
    ASSERT_EQ(r.size(), 2u) << text;
    EXPECT_EQ(r[0], Complex(-80, -80)) << text;
    EXPECT_EQ(r[1], Complex(-80, 80)) << text;
  }
  EXPECT_EQ(parse_pole_list("-1e-3").front(), Complex(-1e-3, 0));
}

TEST(PoleList, ExplicitPairIsTakenOnce) {
  EXPECT_EQ(parse_pole_list("-80+80j,-80-80j").size(), 2u);
}

TEST(PoleList, MalformedPolesAreNamed) {
  for (const char* text :
       {"", "-80+", "abc", "-80+80", "-80++80j", "1,,2", "-80+80jj", "nan", "-inf"}) {
    try {
      (void)parse_pole_list(text);
      FAIL() << text;
    } catch (const DesignError& e) {
      EXPECT_NE(std::string(e.what()).find("malformed pole"), std::string::npos) << text;
    }
  }
}

}  // namespace
}  // namespace slimo::design
