// Identification experiments for the tests: a square wave of current steps (the rigid
// mechanics' experiment), sealed, its fields named at the call.
#pragma once

#include "firmware/identification_set.hpp"

namespace slimo::testing {

struct StepsExperiment {
  float amplitude = 0.3F;
  float duration = 1.0F;
  float travel = 0.2F;
  float speed_limit = 0.9F;
  float period = 0.2F;
  float k_p = 0.0F;
  float k_d = 0.0F;
};

inline firmware::IdentificationSet steps_experiment(const StepsExperiment& e) {
  firmware::IdentificationSet s{};
  s.kind = firmware::ExcitationKind::Steps;
  s.amplitude = e.amplitude;
  s.duration = e.duration;
  s.travel = e.travel;
  s.speed_limit = e.speed_limit;
  s.period = e.period;
  s.k_p = e.k_p;
  s.k_d = e.k_d;
  firmware::seal(s);
  return s;
}

}  // namespace slimo::testing
