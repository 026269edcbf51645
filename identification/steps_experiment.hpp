// A square wave of current steps as the drive's identification set (the rigid mechanics'
// experiment), sealed; its fields named where it is made. The defaults are the rigid axis'
// default experiment (rigid_identification.hpp): 3 s of +-0.3 with a 0.15 s period, centred
// by k_p = 6, k_d = 10, inside +-0.3, below |n| = 0.9.
#pragma once

#include "firmware/identification_set.hpp"

namespace slimo::identification {

struct StepsExperiment {
  float amplitude = 0.3F;
  float duration = 3.0F;
  float travel = 0.3F;
  float speed_limit = 0.9F;
  float period = 0.15F;
  float k_p = 6.0F;
  float k_d = 10.0F;
};

[[nodiscard]] inline firmware::IdentificationSet steps_experiment(const StepsExperiment& e) {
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

}  // namespace slimo::identification
