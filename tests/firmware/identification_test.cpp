// The identification set's validation and the excitation it describes.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "firmware/identification_excitation.hpp"
#include "firmware/identification_set.hpp"
#include "identification/steps_experiment.hpp"
#include "tests/support/enum_names_check.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::firmware {
namespace {

ParameterSet bench() {
  return testing::firmware_set(testing::bench_spec());
}

IdentificationSet steps_set() {
  return identification::steps_experiment(
      {.duration = 2.0F, .travel = 0.05F, .speed_limit = 0.5F, .period = 0.2F, .k_d = 0.5F});
}

TEST(IdentificationSet, AValidSetIsAccepted) {
  EXPECT_EQ(validate(steps_set(), bench(), 0.0F), IdentificationField::None);
  IdentificationSet chirp = steps_set();
  chirp.kind = ExcitationKind::Chirp;
  chirp.f_start = 1.0F;
  chirp.f_end = 200.0F;  // 1 / (2 T_E)
  seal(chirp);
  EXPECT_EQ(validate(chirp, bench(), 0.0F), IdentificationField::None);
}

TEST(IdentificationSet, EachBadFieldIsNamed) {
  const ParameterSet p = bench();
  const float nan = std::nanf("");
  struct Case {
    const char* what;
    std::function<void(IdentificationSet&)> change;
    IdentificationField field;
  };
  const Case cases[] = {
      {"amplitude beyond the current limit",
       [&](auto& s) { s.amplitude = 1.01F * p.gains.k_i * p.i_max; },
       IdentificationField::Amplitude},
      {"amplitude NaN", [&](auto& s) { s.amplitude = nan; }, IdentificationField::Amplitude},
      {"amplitude zero", [](auto& s) { s.amplitude = 0.0F; }, IdentificationField::Amplitude},
      {"duration zero", [](auto& s) { s.duration = 0.0F; }, IdentificationField::Duration},
      {"duration too long", [](auto& s) { s.duration = 601.0F; }, IdentificationField::Duration},
      {"travel beyond the drive's", [&](auto& s) { s.travel = p.travel_max + 1.0F; },
       IdentificationField::Travel},
      {"travel NaN", [&](auto& s) { s.travel = nan; }, IdentificationField::Travel},
      {"speed beyond max_speed", [&](auto& s) { s.speed_limit = 2.0F * p.max_speed; },
       IdentificationField::SpeedLimit},
      {"period below T_E", [&](auto& s) { s.period = 0.5F * p.T_E; }, IdentificationField::Period},
      {"period beyond the duration", [](auto& s) { s.period = 3.0F; }, IdentificationField::Period},
      {"k_p negative", [](auto& s) { s.k_p = -1.0F; }, IdentificationField::Centring},
      {"k_d infinite", [](auto& s) { s.k_d = INFINITY; }, IdentificationField::Centring},
      {"reserved", [](auto& s) { s.reserved[1] = 1; }, IdentificationField::Reserved},
      {"kind", [](auto& s) { s.kind = static_cast<ExcitationKind>(7); }, IdentificationField::Kind},
      {"chirp beyond Nyquist",
       [](auto& s) {
         s.kind = ExcitationKind::Chirp;
         s.f_start = 1.0F;
         s.f_end = 201.0F;
       },
       IdentificationField::Frequencies},
      {"chirp reversed",
       [](auto& s) {
         s.kind = ExcitationKind::Chirp;
         s.f_start = 10.0F;
         s.f_end = 5.0F;
       },
       IdentificationField::Frequencies},
  };
  for (const auto& c : cases) {
    IdentificationSet s = steps_set();
    c.change(s);
    seal(s);
    EXPECT_EQ(validate(s, p, 0.0F), c.field) << c.what;
  }
  IdentificationSet unsealed = steps_set();
  unsealed.amplitude = 0.2F;
  EXPECT_EQ(validate(unsealed, p, 0.0F), IdentificationField::Crc);
  unsealed.magic = 0;
  EXPECT_EQ(validate(unsealed, p, 0.0F), IdentificationField::Magic);
  // The window is checked where the axis stands: near the end of the travel it leaves it.
  EXPECT_EQ(validate(steps_set(), p, p.travel_max - 0.01F), IdentificationField::Travel);
}

TEST(IdentificationSet, NamesRoundTrip) {
  testing::expect_round_trip<ExcitationKind>();
  testing::expect_round_trip<IdentificationField>();
}

constexpr float kT_E = 2.5e-3F;

std::vector<float> open_loop(const IdentificationSet& s) {
  IdentificationSet bare = s;
  bare.k_p = bare.k_d = 0.0F;
  IdentificationExcitation e;
  e.start(bare, kT_E, 0.0F);
  std::vector<float> w;
  while (!e.finished()) {
    w.push_back(e.step(0.0F, 0.0F));
  }
  return w;
}

TEST(IdentificationExcitation, StepsAreASquareWaveOfThePeriod) {
  const auto w = open_loop(steps_set());  // 2 s, period 0.2 s: sign changes every 40 steps
  ASSERT_EQ(w.size(), 800U);
  for (std::size_t k = 0; k < w.size(); ++k) {
    EXPECT_EQ(w[k], (k / 40) % 2 == 0 ? 0.3F : -0.3F) << k;
  }
}

TEST(IdentificationExcitation, PrbsIsAMaximumLengthSequence) {
  IdentificationSet s = steps_set();
  s.kind = ExcitationKind::Prbs;
  s.period = kT_E;  // one bit per step
  s.duration = 2 * 2047 * kT_E;
  const auto w = open_loop(s);
  ASSERT_EQ(w.size(), 2U * 2047U);
  int ones = 0;
  for (std::size_t k = 0; k < 2047; ++k) {
    ones += w[k] > 0.0F ? 1 : 0;
    EXPECT_EQ(w[k], w[k + 2047]) << "period 2047";
  }
  EXPECT_EQ(ones, 1024);  // a maximum-length sequence: 2^(n-1) ones, 2^(n-1) - 1 zeros
  // No shorter period: the sequence differs from each of its shifts below 2047.
  for (std::size_t shift : {1U, 7U, 89U, 23U * 89U / 2U}) {
    int same = 0;
    for (std::size_t k = 0; k < 2047; ++k) {
      same += w[k] == w[(k + shift) % 2047] ? 1 : 0;
    }
    EXPECT_EQ(same, 1023) << shift;  // the two-valued autocorrelation of an m-sequence
  }
}

TEST(IdentificationExcitation, ChirpSweepsItsFrequencies) {
  IdentificationSet s = steps_set();
  s.kind = ExcitationKind::Chirp;
  s.f_start = 2.0F;
  s.f_end = 20.0F;
  const auto w = open_loop(s);  // phase 2 pi (f0 t + (f1 - f0) t^2 / (2 D))
  for (std::size_t k = 0; k < w.size(); k += 37) {
    const double t = static_cast<double>(k) * kT_E;
    const double phase = 2.0 * M_PI * (2.0 * t + 18.0 * t * t / 4.0);
    // The phase is accumulated left-rectangle per step: it lags the integral by at most
    // pi (f1 - f0) T_E t / D, and float32 adds its rounding.
    EXPECT_NEAR(w[k], 0.3 * std::sin(phase - M_PI * 18.0 * kT_E * t / 2.0), 2e-3) << k;
  }
}

TEST(IdentificationExcitation, TheCentringLoopPullsBackToTheStart) {
  IdentificationSet s = steps_set();
  IdentificationExcitation e;
  e.start(s, kT_E, 0.4F);
  EXPECT_FLOAT_EQ(e.step(0.41F, 0.1F), 0.3F - 6.0F * 0.01F - 0.5F * 0.1F);
  EXPECT_FLOAT_EQ(e.step(0.4F, 0.0F), 0.3F);  // at the start, at rest: the excitation alone
}

}  // namespace
}  // namespace slimo::firmware
