// What the SocketCAN transport and `slimo can up|down|state` say on any host, with or without
// AF_CAN. The backend against a real kernel: socketcan_vm_check.cpp (the socketcan_vm test).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "can/bus_factory.hpp"
#include "can/socketcan_netlink.hpp"
#include "tests/support/enum_names_check.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

std::string open_error(const std::string& spec) {
  try {
    (void)can::open_bus(spec);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SocketCan, MissingInterfaceIsNamedAndAfCanMentioned) {
  const std::string e = open_error("socketcan:nosuchcan7");
  EXPECT_NE(e.find("socketcan:nosuchcan7: "), std::string::npos) << e;
  EXPECT_NE(e.find("AF_CAN"), std::string::npos) << e;
  EXPECT_NE(open_error("socketcan:").find("socketcan:IFACE"), std::string::npos);
}

TEST(SocketCan, InterfaceCommandsFailClearly) {
  const auto state = testing::run_slimo("can state nosuchcan7");
  EXPECT_EQ(state.status, 2);
  EXPECT_NE(state.err.find("slimo can state: error: nosuchcan7: no such network interface"),
            std::string::npos)
      << state.err;
  // With --json the failure is one JSON object (cli/command_errors).
  const auto json = testing::run_slimo("can state nosuchcan7 --json");
  EXPECT_EQ(json.status, 2);
  EXPECT_EQ(json.err,
            "{\"class\":\"bad_input\",\"command\":\"can state\",\"exit_status\":2,"
            "\"message\":\"nosuchcan7: no such network interface (a virtual one: ip link add "
            "dev nosuchcan7 type vcan; without it the kernel may lack CAN support, or /sys is not "
            "mounted)\"}\n");
  const auto up = testing::run_slimo("can up lo --bitrate 500000 --restart-ms 100");
  EXPECT_EQ(up.status, 2);
  EXPECT_NE(up.err.find("lo: not a CAN interface"), std::string::npos) << up.err;
  EXPECT_EQ(testing::run_slimo("can down nosuchcan7").status, 2);
  EXPECT_NE(testing::run_slimo("can up").status, 0);  // the interface is required
}

TEST(CanControllerState, NamesRoundTrip) {
  testing::expect_round_trip<can::CanControllerState>();
  EXPECT_EQ(name_of(can::CanControllerState::BusOff), "BUS-OFF");  // as `ip -details` prints it
}

}  // namespace
}  // namespace slimo
