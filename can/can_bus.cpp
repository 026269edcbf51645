#include "can/can_bus.hpp"

#include <fmt/format.h>

namespace slimo::can {

std::string refusals_text(const std::vector<TransportRefusal>& refusals) {
  std::uint64_t total = 0;
  std::string reasons;
  for (const auto& r : refusals) {
    total += r.count;
    if (r.count > 0) {
      reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", r.count, r.reason);
    }
  }
  return reasons.empty() ? fmt::format("{} datagrams refused", total)
                         : fmt::format("{} datagrams refused ({})", total, reasons);
}

class InprocBus::Endpoint final : public CanBus {
 public:
  explicit Endpoint(InprocBus& bus) : bus_(bus) {}
  void send(const BusFrame& f) override { bus_.deliver(*this, f); }
  bool receive(BusFrame& out, std::chrono::milliseconds /*timeout*/) override {
    if (inbox_.empty()) {
      return false;  // nothing will come while this node waits: the bus is in-process
    }
    out = inbox_.front();
    inbox_.pop_front();
    return true;
  }
  void push(const BusFrame& f) { inbox_.push_back(f); }

 private:
  InprocBus& bus_;
  std::deque<BusFrame> inbox_;
};

InprocBus::InprocBus(int endpoints) {
  for (int k = 0; k < endpoints; ++k) {
    endpoints_.push_back(std::make_unique<Endpoint>(*this));
  }
}

InprocBus::~InprocBus() = default;

CanBus& InprocBus::endpoint(int k) {
  return *endpoints_.at(static_cast<std::size_t>(k));
}

void InprocBus::deliver(const Endpoint& from, const BusFrame& f) {
  if (tap_) {
    tap_(f);
  }
  for (auto& e : endpoints_) {
    if (e.get() != &from) {
      e->push(f);
    }
  }
}

}  // namespace slimo::can
