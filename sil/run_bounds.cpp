#include "sil/run_bounds.hpp"

#include <fmt/format.h>

#include "sil/simulation_types.hpp"

namespace slimo::sil {

void EventRateGuard::chattering(double t) {
  throw RunAborted(t, fmt::format("chattering at t = {:.6g} s: more than {} events within {} ms "
                                  "of simulated time (the switching law or a limiter switches "
                                  "without end); lower the gains or check the design",
                                  t, kMaxEventsPerWindow, kEventWindowS * 1e3));
}

}  // namespace slimo::sil
