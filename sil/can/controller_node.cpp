#include "sil/can/controller_node.hpp"

namespace slimo::can {

namespace {
namespace fw = firmware::protocol;
using Raw = std::array<std::int64_t, fw::kMaxSignals>;
}  // namespace

ControllerNode::ControllerNode(CanBus& bus, const firmware::ParameterSet& parameters,
                               const ControllerNodeSettings& settings)
    : bus_(bus), can_(drive_, settings.node_id), bridge_fault_after_(settings.bridge_fault_after) {
  hal_.dac.max = (1 << (settings.dac_bits - 1)) - 1;
  hal_.dac.scale = static_cast<float>(settings.dac_full_scale);
  (void)drive_.load_parameters(parameters);  // as the board loads its NVM at power-up
}

int ControllerNode::poll(std::chrono::milliseconds timeout) {
  int handled = 0;
  BusFrame f;
  while (bus_.receive(f, handled == 0 ? timeout : std::chrono::milliseconds(0))) {
    on_frame(f);
    ++handled;
  }
  return handled;
}

void ControllerNode::on_frame(const BusFrame& f) {
  fw::DecodedFrame d;
  if (fw::decode(f.frame, can_.node_id(), d) == fw::FrameStatus::Accepted) {
    switch (static_cast<fw::Command>(d.message->command)) {
      case fw::Command::SilSpeed:  // the HAL's speed sensors (SpeedSource::Sensor)
        hal_.motor_speed.speed = d.value(fw::signal::SilSpeed::motor_speed);
        hal_.load_speed.speed = d.value(fw::signal::SilSpeed::load_speed);
        return;
      case fw::Command::SilSample:
        on_sample(d, f.time_us);
        return;
      default:
        break;
    }
  }
  (void)can_.receive(f.frame);  // the host's frames, or a refused one (counted)
  flush(f.time_us);
}

std::uint32_t ControllerNode::unwrap(std::uint32_t previous, std::int64_t low24) {
  // The frame carries the counter's low 24 bits: the step since the last sample is their
  // difference modulo 2^24, far larger than any step max_speed allows.
  constexpr std::uint32_t kMask = 0xFFFFFFU;
  std::uint32_t step = (static_cast<std::uint32_t>(low24) - previous) & kMask;
  if ((step & 0x800000U) != 0) {
    step |= ~kMask;  // negative
  }
  return previous + step;  // the first sample counts from the power-up reading, 0
}

void ControllerNode::on_sample(const fw::DecodedFrame& d, std::int64_t time_us) {
  const auto sequence = static_cast<std::uint16_t>(d.integer(fw::signal::SilSample::sequence));
  if (!first_sample_ && sequence == sequence_) {
    ++bridge_.repeated;  // our answer was lost: answer again, do not step twice
    count_anomalies(1);
    send_dac(time_us);
    return;
  }
  if (!first_sample_) {
    const auto ahead = static_cast<std::uint16_t>(sequence - sequence_);
    if (ahead >= 0x8000U) {  // behind the last one (modulo 2^16): late, reordered
      ++bridge_.reordered;
      count_anomalies(1);
      return;  // stale: stepping on it would go back in time
    }
    const auto skipped = static_cast<std::uint16_t>(ahead - 1U);
    bridge_.lost += skipped;
    count_anomalies(skipped);
  }
  hal_.motor.counts = unwrap(hal_.motor.counts, d.integer(fw::signal::SilSample::motor_counts));
  hal_.load.counts = unwrap(hal_.load.counts, d.integer(fw::signal::SilSample::load_counts));
  first_sample_ = false;
  sequence_ = sequence;
  drive_.step();
  can_.after_step(drive_.telemetry().time);
  ++bridge_.samples;
  flush(time_us);
  send_dac(time_us);
}

void ControllerNode::count_anomalies(std::uint64_t n) {
  bridge_.in_a_row = n == 0 ? 0 : bridge_.in_a_row + n;
  if (bridge_fault_after_ > 0 &&
      bridge_.in_a_row > static_cast<std::uint64_t>(bridge_fault_after_)) {
    drive_.report_fault(firmware::FaultCode::BridgeFrameLoss);
  }
}

void ControllerNode::send_dac(std::int64_t time_us) {
  BusFrame out{time_us, {}};
  (void)fw::encode_raw(fw::Command::SilDac, can_.node_id(),
                       Raw{sequence_, hal_.dac.code, hal_.power.on ? 1 : 0}, out.frame);
  bus_.send(out);
}

void ControllerNode::flush(std::int64_t time_us) {
  BusFrame out{time_us, {}};
  while (can_.pop(out.frame)) {
    bus_.send(out);
  }
}

}  // namespace slimo::can
