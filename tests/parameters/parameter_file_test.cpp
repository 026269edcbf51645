#include "parameters/parameter_file.hpp"

#include <filesystem>
#include <fstream>

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "parameters/firmware_parameters.hpp"
#include "tests/support/designs.hpp"

namespace slimo::parameters {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name, const std::string& content) {
  const fs::path path = fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
  std::ofstream(path) << content;
  return path;
}

ParameterFile bench_set() {
  const auto d = testing::make_design({.poles = testing::aligned3(160.0 / 3.0)});
  design::Limits limits;
  limits.speed_limit = design::SpeedLimitMode::Segments;
  const auto a = design::analyse(d, limits, std::nullopt);
  return from_design(d, a, limits);
}

// The ParameterFileError message of `call`, or "no error".
template <typename Call>
std::string error_of_call(Call&& call) {
  try {
    call();
  } catch (const ParameterFileError& e) {
    return e.what();
  }
  return "no error";
}

std::string error_of(const fs::path& path) {
  return error_of_call([&] { (void)read_parameter_file(path); });
}

TEST(ParameterFile, ReadsBackToTheSameValues) {
  const ParameterFile written = bench_set();
  const fs::path path = fs::path(SLIMO_TEST_OUTPUT_DIR) / "bench.toml";
  write_parameter_file(path, written);
  const ParameterFile read = read_parameter_file(path);
  EXPECT_EQ(read.structure, written.structure);
  EXPECT_EQ(read.method, written.method);
  EXPECT_EQ(read.speed_model, written.speed_model);
  EXPECT_EQ(read.T_E, written.T_E);
  EXPECT_EQ(read.kw, written.kw);
  EXPECT_EQ(read.gains.named(), written.gains.named());  // bit for bit
  for (const auto* d : plant_models::parameters_of(written.plant.kind)) {
    EXPECT_EQ(get_parameter(read.plant, *d), get_parameter(written.plant, *d)) << d->name;
  }
  EXPECT_EQ(read.limits.i_max, written.limits.i_max);
  EXPECT_EQ(read.limits.n_max, written.limits.n_max);
  EXPECT_EQ(read.k_mn, written.k_mn);
  ASSERT_EQ(read.speed_segments.size(), 6u);
  for (std::size_t i = 0; i < read.speed_segments.size(); ++i) {
    EXPECT_EQ(read.speed_segments[i].e_start, written.speed_segments[i].e_start);
    EXPECT_EQ(read.speed_segments[i].c, written.speed_segments[i].c);
    EXPECT_EQ(read.speed_segments[i].p, written.speed_segments[i].p);
  }
  EXPECT_EQ(to_toml(read), to_toml(written));
}

TEST(ParameterFile, ErrorsNameFileLineAndKey) {
  const std::string good = to_toml(bench_set());
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const auto line_of = [&](const std::string& text, const std::string& key) {
    const auto at = text.find(key);
    return std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1;
  };
  {
    const std::string s = replaced("K_theta = ", "K_x = 1.0\nK_theta = ");
    const auto e = error_of(temp_file("unknown.toml", s));
    EXPECT_NE(e.find(fmt::format("unknown.toml:{}: unknown key 'K_x' in [controller.gains]",
                                 line_of(s, "K_x"))),
              std::string::npos)
        << e;
  }
  {
    const auto e = error_of(temp_file("missing.toml", replaced("T_a = ", "# T_a = ")));
    EXPECT_NE(e.find("missing key 'T_a' in [plant]"), std::string::npos) << e;
  }
  {
    const std::string s = replaced("te = 0.0025", "te = \"fast\"");
    const auto e = error_of(temp_file("type.toml", s));
    EXPECT_NE(e.find(fmt::format("type.toml:{}: 'te' in [controller] must be a number",
                                 line_of(s, "te = "))),
              std::string::npos)
        << e;
  }
  {
    const auto e = error_of(
        temp_file("structure.toml", replaced("\"position-integrator\"", "\"two-mass-partial\"")));
    EXPECT_NE(e.find("structure two-mass-partial does not fit the rigid plant"), std::string::npos)
        << e;
  }
  {
    const auto e = error_of(temp_file("range.toml", replaced("r_a = 0.0307", "r_a = -1.0")));
    EXPECT_NE(e.find("parameter r_a = -1 is out of range"), std::string::npos) << e;
  }
  {
    const auto e = error_of(temp_file("syntax.toml", replaced("[limits]", "[limits")));
    EXPECT_NE(e.find("syntax.toml:"), std::string::npos) << e;
  }
  {
    const auto e =
        error_of(temp_file("version.toml", replaced("format_version = 1", "format_version = 7")));
    EXPECT_NE(e.find("format_version 7 is not supported"), std::string::npos) << e;
  }
  EXPECT_NE(error_of("/nonexistent/params.toml").find("/nonexistent/params.toml: no such file"),
            std::string::npos);
}

TEST(ParameterFile, SegmentsMustBeOrdered) {
  std::string s = to_toml(bench_set());
  const auto first = s.find("e_start = 0.0");
  ASSERT_NE(first, std::string::npos);
  s.replace(first, 13, "e_start = 0.5");
  const auto e = error_of(temp_file("segments.toml", s));
  EXPECT_NE(e.find("speed_segments must start at e_start = 0"), std::string::npos) << e;
}

// The firmware record takes the structure's own gains: the rigid K_n runs as K_nM, and a
// gain the structure does not feed back is refused, not dropped.
TEST(FirmwareParameters, AGainTheStructureLacksIsRefusedWithItsGains) {
  const ParameterFile bench = bench_set();
  const firmware::ParameterSet b = to_firmware(bench);
  EXPECT_EQ(b.gains.K_nM, static_cast<float>(*bench.gains.find("K_n")));
  EXPECT_EQ(b.gains.K_nL, 0.0F);
  ParameterFile extra = bench_set();
  extra.gains.record.K_mt = 1.5;
  EXPECT_EQ(error_of_call([&] { (void)to_firmware(extra); }),
            "K_mt = 1.5 is not a gain of the position-integrator structure (gains: k_i, K_n, "
            "K_theta, K_R, K_w)");
}

TEST(ParameterFile, AGainKeyTheStructureLacksNamesItsGains) {
  std::string text = to_toml(bench_set());
  text.replace(text.find("K_theta = "), 0, "K_thetaL = 1.0\n");
  const auto e = error_of(temp_file("foreign_gain.toml", text));
  EXPECT_NE(e.find("unknown key 'K_thetaL' in [controller.gains]: the position-integrator "
                   "structure's gains are k_i, K_n, K_theta, K_R, K_w"),
            std::string::npos)
      << e;
}

// A file whose segment_count differs from the segments it lists is refused at the key: the
// drive would otherwise run a list other than the one the file shows (same CRC, silently).
TEST(ParameterFile, SegmentCountMustEqualTheSegmentsListed) {
  const ParameterFile bench = bench_set();
  ASSERT_EQ(bench.speed_segments.size(), 6U);
  EXPECT_EQ(bench.limits.segment_count, 6);
  const std::string good = to_toml(bench);
  for (const int count : {3, 0, 7}) {
    std::string s = good;
    const std::string key = "segment_count = 6";
    const auto at = s.find(key);
    ASSERT_NE(at, std::string::npos);
    s.replace(at, key.size(), fmt::format("segment_count = {}", count));
    const auto line = std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1;
    const auto e = error_of(temp_file("segment_count.toml", s));
    EXPECT_NE(e.find(fmt::format("segment_count.toml:{}: segment_count = {} but 6 "
                                 "[[limits.speed_segments]] are listed",
                                 line, count)),
              std::string::npos)
        << e;
  }
  std::string s = good;
  s.replace(s.find("segment_count = 6"), 17, "segment_count = 9");
  EXPECT_NE(error_of(temp_file("segment_count9.toml", s)).find("segment_count must be 0 to 8"),
            std::string::npos);
}

TEST(ParameterFile, AFixedLimitCountsItsOneSegment) {
  const auto d = testing::make_design({.poles = testing::aligned3(160.0 / 3.0)});
  design::Limits limits;
  limits.speed_limit = design::SpeedLimitMode::Fixed;
  limits.segment_count = 6;  // the request's count does not apply to a fixed limit
  const ParameterFile p = from_design(d, design::analyse(d, limits, std::nullopt), limits);
  EXPECT_EQ(p.limits.segment_count, static_cast<int>(p.speed_segments.size()));
  const fs::path path = temp_file("fixed.toml", to_toml(p));
  EXPECT_EQ(read_parameter_file(path).limits.segment_count, p.limits.segment_count);
}

// The braking curve's current is in the file with the curve, required there and refused
// elsewhere, and reaches the firmware set.
TEST(ParameterFile, TheBrakingCurrentBelongsToTheBrakingCurve) {
  const auto d = testing::make_design({.poles = testing::aligned3(160.0 / 3.0)});
  design::Limits limits;
  limits.speed_limit = design::SpeedLimitMode::BrakingCurve;
  limits.braking_current = 0.85;
  const ParameterFile p = from_design(d, design::analyse(d, limits, std::nullopt), limits);
  const std::string text = to_toml(p);
  const ParameterFile back = read_parameter_file(temp_file("curve.toml", text));
  EXPECT_EQ(back.limits.speed_limit, design::SpeedLimitMode::BrakingCurve);
  EXPECT_DOUBLE_EQ(back.limits.braking_current, 0.85);
  EXPECT_FLOAT_EQ(to_valid_firmware(back, "curve").braking_current, 0.85F);
  std::string missing = text;
  missing.replace(missing.find("braking_current = "), 0, "# ");
  EXPECT_NE(error_of(temp_file("curve_missing.toml", missing)).find("braking_current"),
            std::string::npos);
  std::string above = text;
  above.replace(above.find("braking_current = 0.85"), 22, "braking_current = 1.5");
  EXPECT_NE(error_of(temp_file("curve_above.toml", above))
                .find("curve_above.toml:" /* the line follows */),
            std::string::npos);
  EXPECT_NE(error_of(temp_file("curve_above.toml", above)).find("must be in (0, i_max = 1]"),
            std::string::npos);
  std::string stray = to_toml(bench_set());
  stray.replace(stray.find("k_mn = "), 0, "braking_current = 0.9\n");
  EXPECT_NE(
      error_of(temp_file("curve_stray.toml", stray)).find("braking_current is the braking curve's"),
      std::string::npos);
}

// The analog loop's slew reaches the firmware from the set's plant: u_max / (r_a T_a), the
// rise of (5.46) (the bench's t_hg of 0.815 ms for a step of one).
TEST(ParameterFile, TheCurrentSlewIsThePlantsRise) {
  const ParameterFile p = bench_set();
  const double slew = p.plant.u_max / (p.plant.r_a * p.plant.T_a);
  EXPECT_NEAR(1.0 / slew, 0.815e-3, 1e-6);
  EXPECT_FLOAT_EQ(to_valid_firmware(p, "bench").current_slew, static_cast<float>(slew));
}

TEST(ParameterFile, EncoderCountsMustBeAWholeNumberInRange) {
  const std::string good = to_toml(bench_set());
  for (const std::string value : {"1440.5", "1e30", "0.5"}) {
    std::string s = good;
    s.replace(s.find("N_cap = 1440.0"), 14, "N_cap = " + value);
    const auto e = error_of(temp_file("n_cap.toml", s));
    EXPECT_NE(e.find("n_cap.toml:"), std::string::npos) << e;
    EXPECT_NE(e.find("must be a whole number from 1 to 16777216"), std::string::npos) << e;
  }
}

// k_mn is computed from the gains (2.24, 6.81): a file that changes one without the other is
// refused by the firmware's own rule, naming the field.
TEST(FirmwareParameters, SpeedLimiterCoefficientMustMatchTheGains) {
  ParameterFile p = bench_set();
  EXPECT_EQ(p.k_mn, *p.gains.find("K_n"));
  p.k_mn = 1.0;
  EXPECT_EQ(error_of_call([&] { (void)to_valid_firmware(p, "wd.toml"); }),
            fmt::format("wd.toml: the firmware rejects the parameter set: field k_mn: "
                        "inconsistent with the gains (k_mn = K_nM + K_nL, 2.24, 6.81): set k_mn = "
                        "{} (the speed gains' sum), or design anew",
                        *p.gains.find("K_n")));
}

TEST(FirmwareParameters, DacSettingsAndTheCurrentLimit) {
  EXPECT_EQ(dac_settings_error(12, 1.25, "--dac-bits", "--dac-full-scale"), std::nullopt);
  EXPECT_EQ(dac_settings_error(1, 1.25, "--dac-bits", "--dac-full-scale"),
            "--dac-bits 1 is out of range: the DAC has 2 to 24 bits");
  EXPECT_EQ(dac_settings_error(99, 1.25, "--dac-bits", "--dac-full-scale"),
            "--dac-bits 99 is out of range: the DAC has 2 to 24 bits");
  for (const double fs : {0.0, -1.25, std::nan(""), 1e300}) {
    const auto e = dac_settings_error(12, fs, "--dac-bits", "--dac-full-scale");
    ASSERT_TRUE(e.has_value()) << fs;
    EXPECT_NE(e->find("--dac-full-scale"), std::string::npos) << *e;
    EXPECT_NE(e->find("must be > 0 and at most 1000"), std::string::npos) << *e;
  }
  ParameterFile p = bench_set();
  p.limits.i_max = 2.0;
  const firmware::ParameterSet b = to_valid_firmware(p, "big.toml");
  const double limit = static_cast<double>(b.gains.k_i * b.i_max);
  EXPECT_NO_THROW(check_current_limit_fits_dac(b, limit, "big.toml"));
  const std::string e = error_of_call([&] { check_current_limit_fits_dac(b, 1.25, "big.toml"); });
  EXPECT_NE(e.find(fmt::format("big.toml: the current limit k_i i_max = {} exceeds the DAC's full "
                               "scale 1.25",
                               b.gains.k_i * b.i_max)),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(fmt::format("lower i_max to at most {}", 1.25F / b.gains.k_i)),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("raise the DAC full scale"), std::string::npos) << e;
}

}  // namespace
}  // namespace slimo::parameters
