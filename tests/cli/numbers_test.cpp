// The command line's one number parser (cli/numbers.hpp): what it refuses and how it says so.
#include "cli/numbers.hpp"

#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli/design_options.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo::cli {
namespace {

TEST(Numbers, WholeFiniteTextOnly) {
  EXPECT_EQ(finite_number("-2.5e-3"), -2.5e-3);
  EXPECT_EQ(finite_number("40"), 40.0);
  for (const char* text :
       {"", "nan", "NaN", "inf", "-inf", "1e999", "1.5x", "0.3 ", " 0.3", "+1", "0x10", "1,5"}) {
    EXPECT_FALSE(finite_number(text)) << text;
  }
}

TEST(Numbers, RefusalNamesTheFlagAndTheValue) {
  try {
    (void)parse_number("nan", "--vary T_L HI");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "--vary T_L HI: 'nan' is not a finite number");
  }
  try {
    (void)parse_assignment("T_m=1.5x", "--set", "NAME=VALUE");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "--set T_m: '1.5x' is not a finite number");
  }
  try {
    (void)parse_assignment("=1", "--set", "NAME=VALUE");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "--set '=1': write NAME=VALUE");
  }
  EXPECT_EQ(parse_assignment("T_m=0.25", "--set", "NAME=VALUE"),
            (std::pair<std::string, double>{"T_m", 0.25}));
}

// The flags CLI11 converts refuse the same texts, with the same words after the flag's name.
TEST(Numbers, ConvertedFlagsRefuseWhatTheParserRefuses) {
  for (const char* text : {"nan", "inf", "-inf", "1e999", "2.5e-3x"}) {
    CLI::App app;
    DesignOptions o;
    o.add_to(app, "step");
    try {
      app.parse(std::vector<std::string>{text, "--te"});  // CLI11 reads the vector backwards
      FAIL() << text;
    } catch (const CLI::ValidationError& e) {
      EXPECT_EQ(std::string(e.what()), fmt::format("--te: '{}' is not a finite number", text));
    }
  }
}

TEST(Numbers, RefusedFlagValuesExitWithStatusTwo) {
  for (const char* flag : {"--torque", "--duration", "--delay", "--step", "--i-max"}) {
    const auto r = testing::run_slimo(fmt::format("sil {} nan --json", flag));
    EXPECT_EQ(r.status, 2) << flag;
    EXPECT_NE(r.err.find(fmt::format("{}: 'nan' is not a finite number", flag)), std::string::npos)
        << r.err;
  }
}

}  // namespace
}  // namespace slimo::cli
