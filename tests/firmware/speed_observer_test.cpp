// The digital speed observer (thesis 3.2.3): it tracks the speed quasi-instantaneously and
// its quantization noise stays of the order of (3.11)-(3.12).
#include "firmware/speed_observer.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace slimo::firmware {
namespace {

ParameterSet rigid(float pole) {
  ParameterSet p{};
  p.T_E = 2.5e-3F;
  p.T_theta = 6.316e-3F;
  p.N_cap = 1440.0F;
  p.T_m = 0.278F;
  p.phi = 1.0F;
  p.observer_poles[0] = p.observer_poles[1] = p.observer_poles[2] = pole;
  return p;
}

TEST(DigitalSpeedObserver, ErrorDecaysWithTheChosenPoles) {
  // Exact (unquantized) positions of a motion at constant current: the estimate converges.
  const ParameterSet p = rigid(-400.0F);
  DigitalSpeedObserver o;
  o.configure(p);
  o.reset(0.0F);
  double n = 0.0, theta = 0.0;
  const double T = 2.5e-3, i = 0.5;
  for (int k = 0; k < 200; ++k) {
    o.correct(static_cast<float>(theta));
    o.predict(static_cast<float>(i));
    theta += T / 6.316e-3 * (n + T / 0.278 * i / 2);  // exact ZOH of the rigid model
    n += T / 0.278 * i;
  }
  EXPECT_NEAR(o.correct(static_cast<float>(theta)), n, 1e-3 * std::abs(n));
}

TEST(DigitalSpeedObserver, QuantizationNoiseIsBoundedAtConstantSpeed) {
  // With positions quantized to one count, the speed error stays of the order of the
  // difference-speed quantum n_1q = T_theta/(N_cap T_E) (3.9), as in (3.11)-(3.12).
  const ParameterSet p = rigid(-300.0F);
  DigitalSpeedObserver o;
  o.configure(p);
  o.reset(0.0F);
  const double n = 0.1234, T = 2.5e-3;
  const double n_1q = 6.316e-3 / (1440.0 * T);
  double worst = 0.0, theta = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const float measured = static_cast<float>(std::floor(theta * 1440.0) / 1440.0);
    const float estimate = o.correct(measured);
    o.predict(0.0F);
    if (k > 400) {
      worst = std::max(worst, std::abs(static_cast<double>(estimate) - n));
    }
    theta += n * T / 6.316e-3;
  }
  EXPECT_LT(worst, 2.0 * n_1q);
  EXPECT_GT(worst, 0.05 * n_1q);  // quantization is seen: the test can fail both ways
}

}  // namespace
}  // namespace slimo::firmware
