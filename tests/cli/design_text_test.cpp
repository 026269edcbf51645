// --poles and --kw as text (cli/design_text.hpp).
#include "cli/design_text.hpp"

#include <gtest/gtest.h>

#include "design/design_error.hpp"

namespace slimo::cli {
namespace {

using design::Complex;
using design::DesignError;
using design::ReferenceGainChoice;
using design::Roots;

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

TEST(ReferenceGainChoice, Modes) {
  EXPECT_EQ(parse_reference_gain("xR").kind, ReferenceGainChoice::Kind::IntegratorAtRest);
  const auto zi = parse_reference_gain("zi");
  EXPECT_EQ(zi.kind, ReferenceGainChoice::Kind::CancelSampled);
  EXPECT_FALSE(zi.pole_given);
  const auto zip = parse_reference_gain("zi:-148");
  EXPECT_TRUE(zip.pole_given);
  EXPECT_EQ(zip.value, -148.0);
  EXPECT_EQ(parse_reference_gain("pi:-53.3").kind, ReferenceGainChoice::Kind::CancelContinuous);
  const auto v = parse_reference_gain("8.7");
  EXPECT_EQ(v.kind, ReferenceGainChoice::Kind::Value);
  EXPECT_EQ(v.value, 8.7);
  EXPECT_THROW((void)parse_reference_gain("zi:148"), DesignError);  // not a stable pole
  EXPECT_THROW((void)parse_reference_gain("zz"), DesignError);
  EXPECT_THROW((void)parse_reference_gain("pi:"), DesignError);
}

}  // namespace
}  // namespace slimo::cli
