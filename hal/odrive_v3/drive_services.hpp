// What both drive images of the ODrive v3 (drive_hal.hpp: the digital current loop on the
// board's power stage; external_loop_hal.hpp: w_1 to an external analog loop) share behind
// the firmware's interfaces: the step timer TIM5, the parameter set in flash sector 11
// (flash_storage.hpp), the independent watchdog reloaded at every turn of the super-loop from
// the first valid parameter set on (from then the T_E tick keeps the loop turning) and during
// a flash erase, and the speed inputs of a board without a tachometer (they read zero: the
// firmware's observer estimates the speeds).
#pragma once

#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/board_timers.hpp"
#include "hal/odrive_v3/flash_storage.hpp"
#include "hal/odrive_v3/independent_watchdog.hpp"

namespace slimo::hal::odrive_v3 {

using Mm = cortex_m::MemoryMapped;

inline constexpr float kWatchdogTimeout = 0.05F;  // 20 T_E of 2.5 ms

// The watchdog's reload, once it runs.
class WatchdogReload {
 public:
  explicit WatchdogReload(IndependentWatchdog<Mm>& w) : w_(w) {}
  void start() { running_ = w_.start(kWatchdogTimeout); }
  void operator()() const {
    if (running_) {
      w_.reload_now();
    }
  }

 private:
  IndependentWatchdog<Mm>& w_;
  bool running_ = false;
};

// The flash driver's keep-alive during an erase: the reload above, by reference.
struct WatchdogKeepAlive {
  const WatchdogReload* reload;
  void operator()() const { (*reload)(); }
};

struct SpeedAtRest {
  [[nodiscard]] float read_speed() const { return 0.0F; }
};

class DriveServices {
 public:
  DriveServices() = default;
  DriveServices(const DriveServices&) = delete;
  DriveServices& operator=(const DriveServices&) = delete;

  StepTimer& timer() { return clock; }
  FlashStorage<Mm, Mm, WatchdogKeepAlive>& parameter_storage() { return storage_; }
  SpeedAtRest& motor_speed_sensor() { return speed_; }
  SpeedAtRest& load_speed_sensor() { return speed_; }

  // hal/cortex_m/board.hpp: at every turn of the super-loop.
  void service() { reload_(); }

  StepTimer clock;

 protected:
  ~DriveServices() = default;
  // At a valid parameter set: a no-op when it runs already (the IWDG cannot be stopped).
  void start_watchdog() { reload_.start(); }

 private:
  IndependentWatchdog<Mm> watchdog_{Mm{iwdg::kIwdg}};
  WatchdogReload reload_{watchdog_};
  FlashStorage<Mm, Mm, WatchdogKeepAlive> storage_{Mm{flash::kInterface}, Mm{flash::kSector11},
                                                   WatchdogKeepAlive{&reload_}};
  SpeedAtRest speed_;
};

}  // namespace slimo::hal::odrive_v3
