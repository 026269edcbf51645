// The SocketCAN backend against a real kernel: run inside the test VM (or natively where the
// host has AF_CAN and vcan) on a vcan interface that is up. Statically linked, no test
// framework: the VM's initramfs holds busybox, four modules and this program. Prints one
// line per failed check, "socketcan-vm: N passed, M failed" and "socketcan-vm: PASS" or
// "socketcan-vm: FAIL"; the runner looks for the last line on the serial console.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <functional>
#include <string>

#include "can/bus_factory.hpp"
#include "can/socketcan_bus.hpp"
#include "can/socketcan_netlink.hpp"

namespace {

using namespace std::chrono_literals;
using slimo::can::BusFrame;
using slimo::firmware::protocol::CanFrame;

int passed = 0;
int failed = 0;

void check(bool ok, const std::string& what) {
  ++(ok ? passed : failed);
  std::printf("socketcan-vm: %s %s\n", ok ? "ok  " : "FAIL", what.c_str());
}

// Runs a step that must not throw; a throw is a failed check with the message.
void step(const std::string& what, const std::function<void()>& body) {
  try {
    body();
  } catch (const std::exception& e) {
    check(false, what + ": threw: " + e.what());
  }
}

// The message of what body throws, or "" when it does not.
std::string thrown(const std::function<void()>& body) {
  try {
    body();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

CanFrame frame(std::uint32_t id, bool extended, bool remote, std::uint8_t length) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.remote = remote;
  f.length = length;
  for (std::uint8_t k = 0; k < length && !remote; ++k) {
    f.data[k] = static_cast<std::uint8_t>(0xA0 + k);
  }
  return f;
}

std::int64_t now_us() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000 + t.tv_nsec / 1000;
}

void round_trips(const std::string& iface) {
  slimo::can::SocketCanBus a(iface);
  const auto b = slimo::can::open_bus("socketcan:" + iface);  // through --bus
  for (const CanFrame& f : {frame(0x123, false, false, 8), frame(0x1ABCDE5, true, false, 3),
                            frame(0x7FF, false, true, 4), frame(0x1FFFFFFF, true, true, 0),
                            frame(0x000, false, false, 0)}) {
    const std::int64_t before = now_us();
    a.send({0, f});
    BusFrame got;
    const bool received = b->receive(got, 1000ms);
    check(received && got.frame == f, "round trip id " + std::to_string(f.id) +
                                          (f.extended ? " ext" : " std") +
                                          (f.remote ? " rtr" : ""));
    // The kernel's receive time, on CLOCK_REALTIME: between the send and now.
    check(received && got.time_us >= before - 1000 && got.time_us <= now_us() + 1000,
          "kernel receive timestamp");
  }
  BusFrame own;
  check(!a.receive(own, 50ms), "a socket does not receive its own frames");
}

void filters_and_timeout(const std::string& iface) {
  slimo::can::SocketCanBus sender(iface);
  slimo::can::SocketCanBus filtered(iface, {{0x120, 0x7F0, false}, {0x1000, 0x1FFFF000, true}});
  for (const CanFrame& f : {frame(0x200, false, false, 1), frame(0x120, true, false, 1),
                            frame(0x125, false, false, 2), frame(0x1234, true, false, 1)}) {
    sender.send({0, f});
  }
  BusFrame got;
  check(filtered.receive(got, 1000ms) && got.frame.id == 0x125 && !got.frame.extended,
        "std filter passes 0x125, drops 0x200 and extended 0x120");
  check(filtered.receive(got, 1000ms) && got.frame.id == 0x1234 && got.frame.extended,
        "ext filter passes 0x1234");
  const auto start = std::chrono::steady_clock::now();
  check(!filtered.receive(got, 200ms), "nothing more passes");
  const auto waited = std::chrono::steady_clock::now() - start;
  check(waited >= 190ms && waited < 1000ms, "receive times out after 200 ms");
  filtered.set_filters({});
  sender.send({0, frame(0x200, false, false, 1)});
  check(filtered.receive(got, 1000ms) && got.frame.id == 0x200, "no filters: everything");
}

void error_frames(const std::string& iface) {
  slimo::can::SocketCanBus bus(iface);
  bus.set_error_frames(false);
  bus.set_error_frames(true);
  check(true, "CAN_RAW_ERR_FILTER accepted");
  CanFrame busoff;
  busoff.error = true;
  busoff.id = 0x40;  // CAN_ERR_BUSOFF
  check(slimo::can::reports_bus_off(busoff), "bus-off error frame recognised");
  check(contains(thrown([&] {
                   bus.send({0, busoff});
                 }),
                 "only well-formed data"),
        "sending an error frame is refused");
}

void errors_name_the_interface() {
  const std::string missing = thrown([] { slimo::can::SocketCanBus bus("nosuchcan7"); });
  check(contains(missing, "nosuchcan7") && contains(missing, "no such network interface"),
        "missing interface: " + missing);
  const std::string status = thrown([] { (void)slimo::can::interface_status("nosuchcan7"); });
  check(contains(status, "nosuchcan7: no such network interface"), "state of a missing one");
}

// vcan has no controller: what the real kernel answers, and that we say so.
void libsocketcan_on_vcan(const std::string& iface) {
  step("interface_status", [&] {
    const slimo::can::InterfaceStatus s = slimo::can::interface_status(iface);
    check(s.up && s.virtual_, "status: up and virtual");
    check(s.tx_frames > 0 && s.rx_frames > 0, "link statistics count the frames sent");
    check(!s.state && contains(s.unavailable, "can_get_state failed") &&
              contains(s.unavailable, "virtual CAN interface (vcan)"),
          "state unavailable on vcan, explained: " + s.unavailable);
    check(contains(slimo::can::status_text(s), "state: unavailable"), "state text");
    check(slimo::can::status_json(s)["state"].is_null() && !slimo::can::is_bus_off(s),
          "state json");
  });
  const std::string bitrate = thrown([&] { slimo::can::interface_up(iface, {500000, {}}); });
  check(contains(bitrate, "can_set_bitrate failed") && contains(bitrate, "no bit timing"),
        "bitrate on vcan refused, explained: " + bitrate);
  step("down and up", [&] {
    slimo::can::interface_down(iface);  // can_do_stop: the link goes down
    check(!slimo::can::interface_status(iface).up, "down");
    slimo::can::interface_up(iface);
    check(slimo::can::interface_status(iface).up, "up again");
  });
  const std::string restart = thrown([&] { slimo::can::recover_from_bus_off(iface); });
  check(contains(restart, "can_do_restart failed"), "restart on vcan refused: " + restart);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string iface = argc > 1 ? argv[1] : "vcan0";
  step("round trips", [&] { round_trips(iface); });
  step("filters", [&] { filters_and_timeout(iface); });
  step("error frames", [&] { error_frames(iface); });
  errors_name_the_interface();
  libsocketcan_on_vcan(iface);
  std::printf("socketcan-vm: %d passed, %d failed\n", passed, failed);
  std::printf("socketcan-vm: %s\n", failed == 0 && passed > 0 ? "PASS" : "FAIL");
  return failed == 0 ? 0 : 1;
}
