#include "sil/run_bounds.hpp"

#include <fmt/format.h>

#include "sil/simulation_types.hpp"

namespace slimo::sil {

void EventRateGuard::count(double t) {
  if (t >= window_start_ + kEventWindowS) {
    window_start_ = t;
    in_window_ = 0;
  }
  if (++in_window_ > kMaxEventsPerWindow) {
    throw RunAborted(
        t, fmt::format("chattering at t = {:.6g} s: more than {} events within {} ms of "
                       "simulated time (the switching law or a limiter switches without end); "
                       "lower the gains or check the design",
                       t, kMaxEventsPerWindow, kEventWindowS * 1e3));
  }
}

}  // namespace slimo::sil
