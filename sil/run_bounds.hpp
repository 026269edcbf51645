// The bounds of a SIL run, in one place: every number that sizes a run (its duration, its set
// points and load steps, its pace) has a stated maximum, checked before the run, and a run
// whose event rate explodes (chattering) is stopped after a bounded amount of work instead of
// running at 100 % CPU for ever. The README ("Bounds of a run") and `--help` state them.
#pragma once

#include <cstddef>
#include <cstdint>

namespace slimo::sil {

// The longest simulated time of one run [s]: one virtual hour, 1.44 million control steps at
// T_E = 2.5 ms (a longer study is several runs).
inline constexpr double kMaxDurationS = 3600.0;
// The most control steps (samplings of T_E) of one run: an hour at 0.36 ms.
inline constexpr double kMaxControlSteps = 1.0e7;
// The largest |set point| (theta_c in per-unit positions, or n_c) and |load torque| (per-unit)
// a run takes: far beyond any drive's travel or torque, still exact in the firmware's float32
// to better than a count.
inline constexpr double kMaxSetpoint = 1.0e6;
inline constexpr double kMaxTorque = 1.0e3;
// The most set points or load-torque steps one run schedules.
inline constexpr std::size_t kMaxScheduledSteps = 10'000;
// The most samples of a digital current loop in one run (--current-loop digital:FS): an hour
// at 278 kHz, some minutes of wall time.
inline constexpr double kMaxCurrentSamples = 1.0e9;
// The largest --pace (times real time); 0 is "as fast as possible".
inline constexpr double kMaxPace = 1.0e6;

// Chattering: a run that needs more than kMaxEventsPerWindow integration steps (switchings,
// limiter and friction events) within kEventWindowS of simulated time is stopped. The
// hysteresis loop of the thesis switches at tens of kHz (some tens of events per
// millisecond); this bound is a hundred times that, reached in well under a second of wall
// time.
inline constexpr double kEventWindowS = 1.0e-3;
inline constexpr std::uint64_t kMaxEventsPerWindow = 20'000;

// Counts the events of a run per window of simulated time.
class EventRateGuard {
 public:
  // One event at simulated time t [s]; throws RunAborted naming the cause and the time when
  // the window holding t has more than kMaxEventsPerWindow. Inline: every pass of a run
  // counts, and only the refusal is out of line.
  void count(double t) {
    if (t >= window_start_ + kEventWindowS) {
      window_start_ = t;
      in_window_ = 0;
    }
    if (++in_window_ > kMaxEventsPerWindow) {
      chattering(t);
    }
  }

 private:
  [[noreturn]] static void chattering(double t);
  double window_start_ = 0.0;
  std::uint64_t in_window_ = 0;
};

}  // namespace slimo::sil
