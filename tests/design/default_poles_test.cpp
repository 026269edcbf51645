#include "design/default_poles.hpp"

#include <gtest/gtest.h>

#include "design/design_analysis.hpp"
#include "design/design_error.hpp"
#include "plant_models/datasheet_motor.hpp"

namespace slimo::design {
namespace {

DesignRequest request(const char* preset, Structure s, double T_E = 2.5e-3) {
  DesignRequest r;
  r.plant = plant_models::preset(preset).value();
  r.structure = s;
  r.T_E = T_E;
  return r;
}

double share(const DesignRequest& r) {
  return quantization_share(design_controller(r));
}

// The share the thesis bench takes with the thesis' poles at T_E: what the rule aims at.
double bench_share(Structure s, const char* bench, double T_E = 2.5e-3) {
  DesignRequest r = request(bench, s, T_E);
  r.poles = thesis_poles(s);
  return share(r);
}

TEST(DefaultPoles, TheThesisBenchKeepsTheThesisPolesAtAnySamplingPeriod) {
  // The thesis changes T_E with its poles kept (fig. 5.29 d): so does the rule on the bench.
  for (const double T_E : {0.5e-3, 2.5e-3, 7.5e-3}) {
    const DesignRequest r =
        with_default_poles(request("rigid", Structure::PositionIntegrator, T_E));
    EXPECT_EQ(r.pole_choice.rule, "thesis") << T_E;
    EXPECT_EQ(r.poles, thesis_poles(Structure::PositionIntegrator)) << T_E;
  }
  const DesignRequest two_mass =
      with_default_poles(request("two-mass", Structure::TwoMassComplete));
  EXPECT_EQ(two_mass.pole_choice.rule, "thesis");
  EXPECT_EQ(two_mass.poles, thesis_poles(Structure::TwoMassComplete));
  EXPECT_DOUBLE_EQ(two_mass.poles[0].real(), -148.0);  // 6.10.5
}

// The scale the rule chose is the largest at which the largest gain stays within the bench's
// share: at it the share is reached within the three digits it is rounded to, and never passed.
void expect_largest_scale_within(const DesignRequest& chosen, double target) {
  EXPECT_EQ(chosen.pole_choice.rule, "quantization");
  EXPECT_LT(chosen.pole_choice.scale, 1.0);
  EXPECT_LE(share(chosen), target * (1 + 1e-9));
  DesignRequest faster = chosen;
  for (auto& p : faster.poles) {
    p *= 1.01;  // one percent faster passes the share
  }
  EXPECT_GT(share(faster), target);
  EXPECT_NE(chosen.pole_choice.reason.find("quantization"), std::string::npos);
}

TEST(DefaultPoles, ADatasheetMotorGetsThePolesItsEncoderAllows) {
  DesignRequest r;
  ASSERT_FALSE(plant_models::to_per_unit(plant_models::maxon_f2260_881(), r.plant));
  r.structure = Structure::PositionIntegrator;
  expect_largest_scale_within(with_default_poles(r),
                              bench_share(Structure::PositionIntegrator, "rigid"));
}

TEST(DefaultPoles, AHeavierLoadOrACoarserEncoderSlowsThePoles) {
  DesignRequest heavy = request("rigid", Structure::PositionIntegrator);
  heavy.plant.T_m *= 2.0;  // twice the inertia: twice the speed gain for the same poles
  expect_largest_scale_within(with_default_poles(heavy),
                              bench_share(Structure::PositionIntegrator, "rigid"));
  DesignRequest coarse = request("two-mass", Structure::TwoMassLoad);
  coarse.plant.N_cap /= 4.0;
  expect_largest_scale_within(with_default_poles(coarse),
                              bench_share(Structure::TwoMassLoad, "two-mass"));
}

// On the two-mass axis the gains do not fall with the poles' speed: slower poles than the
// oscillation need a larger K_mt to hold it (6.10.5). With a coarse encoder no scale fits; the
// rule then takes the stable scale with the smallest share, and says so.
TEST(DefaultPoles, WhenNoScaleFitsTheSmallestShareIsTakenAndSaid) {
  DesignRequest coarse = request("two-mass", Structure::TwoMassComplete);
  coarse.plant.N_cap /= 4.0;
  const DesignRequest r = with_default_poles(coarse);
  EXPECT_EQ(r.pole_choice.rule, "smallest-share");
  EXPECT_NE(r.pole_choice.reason.find("no scale of them keeps the gains"), std::string::npos);
  const double chosen = share(r);
  EXPECT_GT(chosen, bench_share(Structure::TwoMassComplete, "two-mass"));
  for (const double k : {0.5, 0.8, 0.95}) {
    DesignRequest other = coarse;
    other.poles = thesis_poles(Structure::TwoMassComplete);
    for (auto& p : other.poles) {
      p *= k;
    }
    EXPECT_GE(share(other), chosen) << k;
  }
}

TEST(DefaultPoles, AFinerEncoderNeverMakesThemFasterThanTheThesis) {
  DesignRequest fine = request("rigid", Structure::Position);
  fine.plant.N_cap *= 100.0;
  const DesignRequest r = with_default_poles(fine);
  EXPECT_EQ(r.pole_choice.rule, "ceiling");
  EXPECT_EQ(r.poles, thesis_poles(Structure::Position));
  EXPECT_LT(share(r), bench_share(Structure::Position, "rigid"));
}

TEST(DefaultPoles, AStateFeedbackStructureHasNoDefault) {
  DesignRequest r = request("rigid", Structure::StateFeedback);
  EXPECT_THROW((void)with_default_poles(r), DesignError);
}

}  // namespace
}  // namespace slimo::design
