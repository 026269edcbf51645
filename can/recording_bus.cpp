#include "can/recording_bus.hpp"

namespace slimo::can {

namespace {

std::int64_t wall_clock_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void RecordingBus::send(const BusFrame& f) {
  last_sent_us_ = f.time_us;
  log(stamp_ == Stamp::Virtual ? f.time_us : wall_clock_us(), f);
  inner_.send(f);
}

bool RecordingBus::receive(BusFrame& out, std::chrono::milliseconds timeout) {
  if (!inner_.receive(out, timeout)) {
    return false;
  }
  log(stamp_ == Stamp::Virtual ? last_sent_us_ : wall_clock_us(), out);
  return true;
}

void RecordingBus::log(std::int64_t time_us, const BusFrame& f) {
  file_.write(format_candump_line({time_us, interface_, f.frame}) + '\n');
}

}  // namespace slimo::can
