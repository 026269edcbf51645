#include "can/drive_monitor.hpp"

#include <fmt/format.h>

namespace slimo::can {

namespace {

// How long ago a message came, for the view: a stale message says its age.
std::string age_text(std::int64_t now_us, std::int64_t then_us) {
  return fmt::format("{:.3f} s ago", static_cast<double>(now_us - then_us) * 1e-6);
}

std::string signals_text(const FrameDecoding& d) {
  std::string text;
  for (const auto& s : d.signals) {
    text += fmt::format("  {}={}", s.definition->name, value_text(s));
  }
  return text;
}

}  // namespace

DriveMonitor::DriveMonitor(std::uint8_t node_id) : decode_(builtin_decoder(node_id)) {}

void DriveMonitor::take(const BusFrame& f) {
  ++frames_;
  FrameDecoding d = decode_(f.frame);
  if (d.message == nullptr) {
    ++unknown_;
    ++unknown_by_reason_[d.unknown];
    return;
  }
  if (d.message->name == "Telemetry") {
    keep_telemetry(f.time_us, d);
  }
  Latest& latest = messages_[d.message->name];
  latest.time_us = f.time_us;
  ++latest.count;
  latest.decoding = std::move(d);
}

void DriveMonitor::keep_telemetry(std::int64_t time_us, const FrameDecoding& d) {
  TelemetrySample sample{time_us, 0.0, 0.0, 0.0};
  for (const auto& s : d.signals) {
    const std::string& name = s.definition->name;
    double* field = name == "position"            ? &sample.theta
                    : name == "speed"             ? &sample.n
                    : name == "current_reference" ? &sample.w1
                                                  : nullptr;
    if (field != nullptr) {
      *field = s.value;
    }
  }
  telemetry_.push_back(sample);
  while (telemetry_.front().time_us < time_us - kTelemetryWindowUs) {
    telemetry_.pop_front();
  }
}

std::string DriveMonitor::render(std::string_view title, std::int64_t now_us,
                                 const std::vector<TransportRefusal>& refusals) const {
  std::string view = fmt::format("{}: {} frames, {} unknown\n", title, frames_, unknown_);
  if (messages_.empty()) {
    view += "  no frame of the drive yet\n";
  }
  for (const auto& [name, latest] : messages_) {
    view += fmt::format("  {:<20} {:>7} frames, {}:{}\n", name, latest.count,
                        age_text(now_us, latest.time_us), signals_text(latest.decoding));
  }
  for (const auto& [reason, count] : unknown_by_reason_) {
    view += fmt::format("  unknown: {} ({} frames)\n", reason, count);
  }
  if (!refusals.empty()) {
    view += "  refused by the transport: " + refusals_text(refusals) + "\n";
  }
  return view;
}

}  // namespace slimo::can
