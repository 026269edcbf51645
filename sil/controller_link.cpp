#include "sil/controller_link.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "firmware/drive_controller.hpp"
#include "hal/host/host_hal.hpp"
#include "sil/hybrid_simulation.hpp"

namespace slimo::sil {

namespace {

// The step whose sample is nearest time t (a tie goes to the earlier step), once per set point:
// the drive's clock counts steps. A time past 2^62 steps is never reached.
firmware::StepCount nearest_step(double t, double T_E) {
  constexpr double kNever = 4.6e18;  // about 2^62, inside StepCount's range
  return t > 0.5 * T_E
             ? static_cast<firmware::StepCount>(std::min(std::ceil(t / T_E - 0.5), kNever))
             : 0;
}

class DirectLink final : public ControllerLink {
 public:
  explicit DirectLink(const HybridSetup& s) : drive_(hal_) {
    hal_.dac.max = (1 << (s.dac.bits - 1)) - 1;
    hal_.dac.scale = static_cast<float>(s.dac.full_scale);
    (void)drive_.load_parameters(s.parameters);
    (void)drive_.enable();
    const double T_E = drive_.parameters().T_E;
    for (const auto& sp : s.setpoints) {
      (void)drive_.queue_setpoint(nearest_step(sp.t, T_E), static_cast<float>(sp.value));
    }
    if (s.identification) {
      const auto start = drive_.identify(*s.identification);
      if (start.status != firmware::CommandStatus::Accepted) {
        throw std::runtime_error(fmt::format("the drive refused the identification experiment: {}",
                                             name_of(start.field)));
      }
    }
  }

  ControllerOutputs step(double /*t*/, const SensorReadings& in) override {
    hal_.motor.counts = in.motor_counts;
    hal_.load.counts = in.load_counts;
    hal_.motor_speed.speed = in.n_M;
    hal_.load_speed.speed = in.n_L;
    hal_.current.latest = {static_cast<float>(in.current_mean), in.current_samples};
    drive_.step();
    const auto& tel = drive_.telemetry();
    ControllerOutputs out;
    out.dac_code = hal_.dac.code;
    out.bridge_enabled = hal_.power.on;
    out.reference = static_cast<double>(tel.reference);
    out.e_n = static_cast<double>(tel.control.speed.e);
    out.w_n = static_cast<double>(tel.control.speed.w);
    out.e_1 = static_cast<double>(tel.control.current.e);
    out.x_R = static_cast<double>(tel.x_R);
    out.speed_limited = tel.control.speed.active;
    out.current_limited = tel.control.current.active;
    out.state = drive_.state();
    out.fault = drive_.fault();
    if (tel.identification_step) {  // as its IdentificationSample carries it
      out.identification = IdentificationReading{
          sequence_++, static_cast<std::uint32_t>(tel.motor_counts) & kIdentificationCountsMask,
          static_cast<std::uint32_t>(tel.load_counts) & kIdentificationCountsMask,
          static_cast<double>(tel.w1_output), std::nullopt};
      if (tel.current.samples > 0) {  // as its IdentificationCurrent carries it
        out.identification->current = static_cast<double>(tel.current.mean);
      }
    }
    return out;
  }

 private:
  hal::host::HostHal hal_;
  firmware::DriveController<hal::host::HostHal> drive_;
  std::uint8_t sequence_ = 0;  // of the identification's next sample
};

}  // namespace

IdentificationReading identification_reading(const firmware::protocol::DecodedFrame& sample) {
  namespace S = firmware::protocol::signal::IdentificationSample;
  return {static_cast<std::uint8_t>(sample.integer(S::sequence)),
          static_cast<std::uint32_t>(sample.integer(S::motor_counts)),
          static_cast<std::uint32_t>(sample.integer(S::load_counts)),
          static_cast<double>(sample.value(S::current_reference)), std::nullopt};
}

bool attach_current(IdentificationReading& r, const firmware::protocol::DecodedFrame& current) {
  namespace C = firmware::protocol::signal::IdentificationCurrent;
  if (current.integer(C::sequence) != r.sequence) {
    return false;
  }
  r.current = static_cast<double>(current.value(C::measured_current));
  return true;
}

std::unique_ptr<ControllerLink> direct_link(const HybridSetup& setup) {
  return std::make_unique<DirectLink>(setup);
}

}  // namespace slimo::sil
