// Processor in the loop (issue 7): the Cortex-M4F image in QEMU against the host plant over
// SLCAN, on both machines: the mps2-an386 and the STM32F405 of the ODrive v3 port's
// netduinoplus2 variant (issue 18). The PIL trace must match the host SIL's within float32 rounding
// (1e-5 of each column's full scale), the metrics must agree, and the target reports its cost.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "can/bus_factory.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "firmware/supervisor.hpp"
#include "sil/bus_link.hpp"
#include "sil/pil/pil_run.hpp"
#include "sil/pil/qemu_target.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/firmware_sets.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
namespace bridge = firmware::protocol::sil_bridge;
using testing::run_slimo;
using Raw = std::array<std::int64_t, fw::kMaxSignals>;

const std::filesystem::path kImageDir = SLIMO_TARGET_IMAGE_DIR;
const std::filesystem::path kImage = kImageDir / "slimo-mps2-an386.elf";
const std::filesystem::path kOdriveImageDir = SLIMO_ODRIVE_IMAGE_DIR;

// The SIL-bridge image of each QEMU machine.
struct Machine {
  std::string name;
  std::filesystem::path image;
};
const std::vector<Machine> kMachines = {
    {"mps2-an386", kImage},
    {"netduinoplus2", kOdriveImageDir / "slimo-odrive-v3-netduinoplus2.elf"},
};
const std::filesystem::path kOut = SLIMO_TEST_OUTPUT_DIR;
const std::string kSource = SLIMO_SOURCE_DIR;

using Columns = std::map<std::string, std::vector<double>>;

Columns read_trace(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) {
    names.push_back(name);
  }
  Columns c;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t k = 0; k < names.size() && std::getline(row, cell, ','); ++k) {
      c[names[k]].push_back(std::stod(cell));
    }
  }
  return c;
}

// The largest difference of each column, relative to the column's full scale in the SIL run.
std::map<std::string, double> relative_differences(const Columns& sil, const Columns& pil) {
  std::map<std::string, double> worst;
  for (const auto& [name, a] : sil) {
    const auto& b = pil.at(name);
    EXPECT_EQ(a.size(), b.size()) << name;
    double scale = 0.0;
    for (const double v : a) {
      scale = std::max(scale, std::abs(v));
    }
    double d = 0.0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
      d = std::max(d, std::abs(a[k] - b[k]));
    }
    worst[name] = scale > 0.0 ? d / scale : d;
  }
  return worst;
}

struct Runs {
  nlohmann::json sil, pil;
};

// The same flags to `slimo sil` and `slimo pil` on `machine`; compares the traces and the
// metrics.
Runs compare_sil_and_pil(const std::string& name, const std::string& flags,
                         const Machine& machine) {
  const auto sil_csv = kOut / ("pil_test_" + name + "_sil.csv");
  const auto pil_csv = kOut / ("pil_test_" + name + "_" + machine.name + "_pil.csv");
  const auto sil = run_slimo("sil --json " + flags + " --trace " + sil_csv.string());
  const auto pil = run_slimo("pil --json --machine " + machine.name + " --image " +
                             machine.image.string() + " " + flags + " --trace " + pil_csv.string());
  EXPECT_EQ(sil.status, 0) << sil.err;
  EXPECT_EQ(pil.status, 0) << pil.err;
  Runs r;
  if (sil.status != 0 || pil.status != 0) {
    return r;
  }
  r.sil = sil.json();
  r.pil = pil.json();
  for (const auto& [column, d] : relative_differences(read_trace(sil_csv), read_trace(pil_csv))) {
    EXPECT_LT(d, 1e-5) << name << ": column " << column << " differs by " << d
                       << " of its full scale";
  }
  EXPECT_EQ(r.pil["current_limit_reversals"], r.sil["current_limit_reversals"]);
  EXPECT_EQ(r.pil["outcome"], r.sil["outcome"]) << name;
  EXPECT_EQ(r.pil["final_state"], r.sil["final_state"]) << name;
  EXPECT_EQ(r.pil["faults"], r.sil["faults"]) << name;
  for (const char* m : {"rise_time_s", "overshoot_pct", "settling_time_s", "peak_current",
                        "peak_speed", "final_error", "max_switching_hz"}) {
    EXPECT_EQ(r.pil[m].is_null(), r.sil[m].is_null()) << name << ": " << m;  // not reached
    if (!r.sil[m].is_null() && !r.pil[m].is_null()) {
      const double a = r.sil[m].get<double>(), b = r.pil[m].get<double>();
      EXPECT_NEAR(b, a, 1e-6 * std::max(1.0, std::abs(a))) << name << ": " << m;
    }
  }
  // The target's figures: the step's cost in instructions, and the stack it used.
  EXPECT_GT(r.pil["steps"].get<double>(), 0.0);
  EXPECT_GT(r.pil["step_instructions_mean"].get<double>(), 50.0);
  EXPECT_LE(r.pil["step_instructions_mean"].get<double>(),
            r.pil["step_instructions_max"].get<double>());
  EXPECT_LE(r.pil["step_instructions_max"].get<double>(), 1500.0) << "the goal of issue 7";
  EXPECT_GT(r.pil["stack_used_bytes"].get<double>(), 0.0);
  EXPECT_LT(r.pil["stack_used_bytes"].get<double>(), r.pil["stack_size_bytes"].get<double>());
  return r;
}

TEST(Pil, BenchOfFig534MatchesTheSil) {
  for (const Machine& m : kMachines) {
    const Runs r = compare_sil_and_pil("bench", "", m);  // no flags: the bench, as slimo sil
    EXPECT_EQ(r.pil["structure"], "position-integrator");
    EXPECT_EQ(r.pil["machine"], m.name);
  }
}

// The braking curve's step (the sampled characteristic, the landing's Newton) on the board: the
// same move as the host's, within the 1500 instructions a step may take.
TEST(Pil, TheBrakingCurveRunsOnTheBoardAsInTheSil) {
  for (const Machine& m : kMachines) {
    const Runs r = compare_sil_and_pil("braking_curve", "--speed-limit braking-curve", m);
    EXPECT_LE(r.pil["time_optimal_ratio"].get<double>(), 1.10);  // issue 20's target
  }
}

// The board's CAN traffic, recorded in virtual time, is what the host's firmware produces from
// the same inputs, frame for frame (but for the step durations, which are the processor's).
TEST(Pil, TheBoardsRecordingReplaysOnTheHost) {
  const auto log = kOut / "pil_test_bench.log";
  const auto pil =
      run_slimo("pil --image " + kImage.string() + " --duration 0.2 --candump " + log.string());
  ASSERT_EQ(pil.status, 0) << pil.err;
  const auto check = run_slimo("replay " + log.string() + " --check --json");
  EXPECT_EQ(check.status, 0) << check.out << check.err;
  const std::string first = testing::slurp(log).substr(0, 20);
  EXPECT_EQ(first, "(0000000000.000000) ") << "virtual time, not the host's clock";
}

TEST(Pil, TwoMassPartialStepMatchesTheSil) {
  for (const Machine& m : kMachines) {
    const Runs r = compare_sil_and_pil(
        "two_mass",
        "--scenario " + kSource + "/scenarios/fig-6-19-partial-structure.toml --duration 0.35", m);
    EXPECT_EQ(r.pil["structure"], "two-mass-partial");
  }
}

TEST(Pil, RunsAtTe250usWithADesignForThatPeriod) {
  for (const Machine& m : kMachines) {
    const Runs r = compare_sil_and_pil("te250us", "--te 0.00025 --step 0.04 --duration 0.12", m);
    EXPECT_DOUBLE_EQ(r.pil["te"].get<double>(), 0.00025);
    EXPECT_NEAR(r.pil["steps"].get<double>(), r.sil["sim_seconds"].get<double>() / 0.00025, 1.0);
  }
}

TEST(Pil, RefusesWhatItCannotRun) {
  const auto no_image = run_slimo("pil --image /nonexistent/slimo.elf");
  EXPECT_NE(no_image.status, 0);
  EXPECT_NE(no_image.err.find("/nonexistent/slimo.elf"), std::string::npos) << no_image.err;
  // An image linked for the other machine: refused before QEMU boots it into silence.
  const auto other = run_slimo("pil --machine netduinoplus2 --image " + kImage.string());
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("an image whose code starts at 0x00000000, not an image for "
                           "--machine netduinoplus2 (its code starts at 0x08000000)"),
            std::string::npos)
      << other.err;
  EXPECT_EQ(run_slimo("pil --machine vexpress").status, 2);
  const auto no_qemu = run_slimo("pil --image " + kImage.string() + " --qemu /nonexistent/qemu");
  EXPECT_NE(no_qemu.status, 0);
  EXPECT_NE(no_qemu.err.find("/nonexistent/qemu"), std::string::npos) << no_qemu.err;
  const auto continuous = run_slimo("pil --image " + kImage.string() + " --mode continuous-ideal");
  EXPECT_NE(continuous.status, 0);
  EXPECT_NE(continuous.err.find("hybrid"), std::string::npos) << continuous.err;
  // The board's DAC is the bench's 12 bits: a run modelling another one cannot be run on it.
  const auto scenario = kOut / "pil_test_dac10.toml";
  std::ofstream(scenario) << "[run]\ndac_bits = 10\n\n[[setpoint]]\nt = 0.0\nvalue = 0.04\n";
  const auto dac = run_slimo("pil --image " + kImage.string() + " --scenario " + scenario.string());
  EXPECT_NE(dac.status, 0);
  EXPECT_NE(dac.err.find("10 bits"), std::string::npos) << dac.err;
}

// Both images of the board: the SIL bridge's (slimo pil) and the plain drive's.
TEST(TargetImage, HasEveryFormatAndASizeReport) {
  for (const auto& [dir, image] :
       {std::pair{kImageDir, "slimo-mps2-an386"}, std::pair{kImageDir, "slimo-mps2-an386-drive"},
        std::pair{kOdriveImageDir, "slimo-odrive-v3-netduinoplus2"}}) {
    for (const char* ext : {".elf", ".bin", ".hex", ".map", ".size.json"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / (std::string(image) + ext))) << image << ext;
    }
    const auto report =
        nlohmann::json::parse(testing::slurp(dir / (std::string(image) + ".size.json")));
    const auto flash = report["flash_bytes"].get<std::uint64_t>();
    const auto ram = report["ram_bytes"].get<std::uint64_t>();
    EXPECT_GT(flash, 10'000U) << image;
    EXPECT_LE(flash, 256U * 1024U) << image;
    EXPECT_GT(ram, 4096U) << image;
    EXPECT_LE(ram, 64U * 1024U) << image;
    // The .bin is what a programmer writes: the flash image, vectors first.
    EXPECT_EQ(std::filesystem::file_size(dir / (std::string(image) + ".bin")), flash) << image;
    EXPECT_EQ(report["sections"][".stack"].get<std::uint64_t>() / 1024U, 4U) << image;
  }
}

// The board's serial line as a plain TCP client (the fault probe speaks no SLCAN).
std::string read_serial_line(const std::string& bus) {
  const auto port = std::stoi(bus.substr(bus.rfind(':') + 1));
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
    ::close(fd);
    return "";
  }
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  std::string line;
  char c = 0;
  while (::read(fd, &c, 1) == 1 && c != '\r') {
    line += c;
  }
  ::close(fd);
  return line;
}

TEST(TargetImage, AFaultExceptionIsRecordedAndResetsTheBoard) {
  pil::QemuSettings q;
  q.image = kImageDir / "slimo-mps2-an386-fault-probe.elf";
  pil::QemuTarget target(q);
  // The probe faults on an undefined instruction, the handler records it and resets; after
  // the reset the probe reports the record: a UsageFault (4) with CFSR.UNDEFINSTR.
  EXPECT_EQ(read_serial_line(target.bus()), "FAULT 4 CFSR 00010000");
}

// Issue 18's bound on the fast current interrupt (hal/odrive_v3/fast_current_loop.hpp): at most
// 300 instructions a call, so that 40 kHz takes under 8 % of the STM32F405 at 168 MHz. The
// probe times 1000 calls that each switch the bridge with TIM5 (50 MHz in QEMU), of the variant
// that forces the bridge and of the fixed-frequency PWM's (pwm_current_loop.hpp); under
// -icount shift=6 an instruction is 64 ns.
TEST(TargetImage, TheFastCurrentInterruptTakesAtMost300Instructions) {
  pil::QemuSettings q;
  q.machine = "netduinoplus2";
  q.image = kOdriveImageDir / "slimo-odrive-v3-fast-loop-probe.elf";
  pil::QemuTarget target(q);
  std::istringstream line(read_serial_line(target.bus()));
  std::string word;
  double ticks = 0.0, calls = 0.0, pwm_ticks = 0.0;
  line >> word >> ticks >> calls >> pwm_ticks;
  ASSERT_EQ(word, "FAST");
  ASSERT_GT(calls, 0.0);
  const auto per_call = [&](double t) {
    return t / calls * (1e9 / 50e6) / target.ns_per_instruction();
  };
  for (const auto& [name, instructions] : {std::pair{"forcing the bridge", per_call(ticks)},
                                           std::pair{"fixed-frequency PWM", per_call(pwm_ticks)}}) {
    EXPECT_GT(instructions, 10.0) << name;
    EXPECT_LE(instructions, 300.0) << name;
    std::cout << "fast current interrupt, " << name << ": " << instructions
              << " instructions a call\n";
  }
  RecordProperty("fast_loop_instructions", std::to_string(per_call(ticks)));
  RecordProperty("pwm_loop_instructions", std::to_string(per_call(pwm_ticks)));
}

// QEMU killed while it runs the board: the run ends with what ran, the verdict "aborted" and
// the reason (exit 3); what the board would have reported (its stack, the step's cost in
// instructions) is null, not a figure read from a board that is gone.
TEST(TargetImage, AKilledQemuAbortsThePilRunWithItsResult) {
  const auto err = kOut / "pil_killed_qemu.err";
  const auto out = kOut / "pil_killed_qemu.json";
  const pid_t pil = testing::spawn({"pil", "--duration", "600", "--json"}, err, out);
  ASSERT_TRUE(testing::await_text(err, "% (", 60)) << testing::slurp(err);  // under way
  const pid_t qemu = testing::await_child(pil, 10);
  ASSERT_GT(qemu, 0);
  kill(qemu, SIGKILL);
  EXPECT_EQ(testing::wait_exit(pil, 60), 3) << testing::slurp(err);
  const auto j = nlohmann::json::parse(testing::slurp(out));
  EXPECT_EQ(j["outcome"], "aborted");
  EXPECT_NE(j["abort_reason"].get<std::string>().find("the link to controller node 1 failed"),
            std::string::npos)
      << j["abort_reason"];
  EXPECT_GT(j["sim_seconds"].get<double>(), 0.5);
  EXPECT_TRUE(j["step_instructions_mean"].is_null());
  EXPECT_TRUE(j["stack_used_bytes"].is_null());
}

// The board in a QEMU the user started, with `slimo plant` as the other node: the same run.
TEST(TargetImage, SlimoPlantRunsInLockstepWithTheBoard) {
  pil::QemuSettings q;
  q.image = kImage;
  pil::QemuTarget target(q);
  const std::string flags = " --json --duration 0.3";
  const auto plant = run_slimo("plant --bus " + target.bus() + " --download-parameters" + flags);
  const auto sil = run_slimo("sil" + flags);
  ASSERT_EQ(plant.status, 0) << plant.err;
  ASSERT_EQ(sil.status, 0) << sil.err;
  EXPECT_EQ(plant.json()["outcome"], sil.json()["outcome"]);
  for (const char* m : {"rise_time_s", "peak_current", "peak_speed", "final_error"}) {
    ASSERT_EQ(plant.json()[m].is_null(), sil.json()[m].is_null()) << m;  // not reached
    if (!sil.json()[m].is_null()) {
      EXPECT_DOUBLE_EQ(plant.json()[m].get<double>(), sil.json()[m].get<double>()) << m;
    }
  }
  // Without the download the board has no set: the handshake says so instead of running.
  pil::QemuTarget fresh(q);
  const auto refused = run_slimo("plant --bus " + fresh.bus() + flags);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("another parameter set"), std::string::npos) << refused.err;
}

// Issue 17 on the board: `slimo identify --sil --bus` runs the drive's experiment on the
// firmware in QEMU against the simulated axis, and `slimo commission --sil --bus` the
// experiment and the verification step on it, one run after the other (the board restarts at
// the next run's SilOpen): the numbers are those of the firmware in the host's process.
TEST(TargetImage, IdentifyAndCommissionRunOnTheBoard) {
  pil::QemuSettings q;
  q.image = kImage;
  pil::QemuTarget target(q);
  const std::string axis = " --sil --set T_m=0.5 --friction 0.02 --json";
  const auto on_board = run_slimo("identify --bus " + target.bus() + axis);
  const auto here = run_slimo("identify" + axis);
  ASSERT_EQ(on_board.status, 0) << on_board.err;
  ASSERT_EQ(here.status, 0) << here.err;
  EXPECT_EQ(on_board.json()["parameters"], here.json()["parameters"]);
  EXPECT_EQ(on_board.json()["drive_bus"], target.bus());
  EXPECT_EQ(on_board.json()["experiment"]["current"], "measured");  // the board streamed it

  // The same board again: its served run ended, the commission's runs restart it.
  const auto commissioned = run_slimo("commission --bus " + target.bus() + axis);
  const auto reference = run_slimo("commission" + axis);
  ASSERT_EQ(commissioned.status, 0) << commissioned.err;
  ASSERT_EQ(reference.status, 0) << reference.err;
  const auto c = commissioned.json(), r = reference.json();
  EXPECT_EQ(c["verdict"], "commissioned");
  EXPECT_EQ(c["measured"], r["measured"]);
  EXPECT_EQ(c["identified"]["parameters"], r["identified"]["parameters"]);
}

// The board speaks the SLCAN of python-can: its slcan interface opens the link (C, S8, O:
// acknowledged), asks for a parameter word and the board's status, and decodes the answers.
TEST(TargetImage, PythonCanSlcanTalksToTheBoard) {
  pil::QemuSettings q;
  q.image = kImage;
  pil::QemuTarget target(q);
  const std::string bus = target.bus();  // slcan:tcp:127.0.0.1:PORT
  const auto r = testing::run_command("/usr/bin/python3 " + kSource +
                                      "/tests/target/python_can_board.py socket://" +
                                      bus.substr(std::string("slcan:tcp:").size()) + " 1");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameter_value"].size(), 5U);  // index 0, the word: no set on a fresh board
  EXPECT_EQ(j["parameter_value"][0], 0);
  ASSERT_EQ(j["board_status"].size(), 7U);
  const int stack_size = j["board_status"][2].get<int>() | j["board_status"][3].get<int>() << 8;
  const int timer_khz = j["board_status"][5].get<int>() | j["board_status"][6].get<int>() << 8;
  EXPECT_EQ(stack_size, 4096);
  EXPECT_EQ(timer_khz, 25000);  // the AN386's 25 MHz
}

// The address of a symbol of the image, from the toolchain's nm.
std::string symbol_address(const std::filesystem::path& elf, const std::string& name) {
  const auto r = testing::run_command("arm-none-eabi-nm -C " + elf.string());
  std::stringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.size() > name.size() &&
        line.compare(line.size() - name.size(), name.size(), name) == 0) {
      return "0x" + line.substr(0, line.find(' '));
    }
  }
  return "";
}

// A fault record left by a processor fault (written into .noinit by QEMU's loader, as the
// handler would have left it before the reset): the board reports the exception in
// BoardStatus and latches fault 9 (ProcessorFault, coasting) when the drive is enabled.
void expect_a_fault_record_at_boot_reported_and_latched(const Machine& m) {
  SCOPED_TRACE(m.name);
  const std::string record = symbol_address(m.image, "slimo::hal::cortex_m::fault_record");
  ASSERT_FALSE(record.empty());
  const auto word = [](const std::string& address, std::uint32_t offset, std::uint32_t value) {
    return "loader,addr=" + std::to_string(std::stoul(address, nullptr, 16) + offset) +
           ",data=" + std::to_string(value) + ",data-len=4";
  };
  pil::QemuSettings q;
  q.machine = m.name;
  q.image = m.image;
  q.extra_args = {"-device", word(record, 0, 0x464C5453U),  // FaultRecord::kValid
                  "-device", word(record, 4, 2)};           // MemManage
  pil::QemuTarget target(q);
  const auto bus = can::open_bus(target.bus());
  sil::BusLinkSettings s;
  can::await_controller(*bus, s);
  const auto status =
      can::ask(*bus, s, fw::Command::BoardStatusRequest, {}, fw::Command::BoardStatus, 0, {});
  ASSERT_TRUE(status);
  EXPECT_EQ(status->integer(fw::signal::BoardStatus::processor_fault), 2);
  can::download_parameters(*bus, s, testing::firmware_set(testing::bench_spec()), {});
  // A step emits the heartbeat: let the timer pace the drive, enable it, read the heartbeat.
  can::BusFrame f;
  ASSERT_TRUE(fw::encode_raw(bridge::SilBridgeCommand::BoardClock, s.node_id,
                             Raw{static_cast<std::int64_t>(bridge::BoardClockSource::Timer)},
                             f.frame));
  bus->send(f);
  const auto heartbeat = can::ask(
      *bus, s, fw::Command::DriveCommand,
      Raw{static_cast<std::int64_t>(fw::DriveCommandAction::Enable)}, fw::Command::Heartbeat, 0, {},
      [](const fw::DecodedFrame& d) { return d.integer(fw::signal::Heartbeat::state) != 0; });
  ASSERT_TRUE(heartbeat);
  EXPECT_EQ(heartbeat->integer(fw::signal::Heartbeat::fault),
            static_cast<std::int64_t>(firmware::FaultCode::ProcessorFault));
  EXPECT_EQ(heartbeat->integer(fw::signal::Heartbeat::state),
            static_cast<std::int64_t>(firmware::DriveState::Fault));
}

TEST(TargetImage, AFaultRecordAtBootIsReportedAndLatched) {
  for (const Machine& m : kMachines) {
    expect_a_fault_record_at_boot_reported_and_latched(m);
  }
}

// The board on its own clock: after BoardClock Timer, the T_E tick (TIMER0, TIM2) steps the
// drive with no sample from the host, so telemetry keeps coming while the host only listens.
void expect_the_timer_tick_paces_the_step(const Machine& m) {
  SCOPED_TRACE(m.name);
  pil::QemuSettings q;
  q.machine = m.name;
  q.image = m.image;
  pil::QemuTarget target(q);
  const auto bus = can::open_bus(target.bus());
  sil::BusLinkSettings s;
  can::await_controller(*bus, s);
  const auto send = [&](auto c, const Raw& raw) {  // a command of either definition
    can::BusFrame f;
    ASSERT_TRUE(fw::encode_raw(c, s.node_id, raw, f.frame));
    bus->send(f);
  };
  // Without a parameter set there is no T_E: refused, and counted in the heartbeat.
  send(bridge::SilBridgeCommand::BoardClock,
       Raw{static_cast<std::int64_t>(bridge::BoardClockSource::Timer)});
  const auto set = testing::firmware_set(testing::bench_spec());
  can::download_parameters(*bus, s, set, {});
  send(bridge::SilBridgeCommand::BoardClock,
       Raw{static_cast<std::int64_t>(bridge::BoardClockSource::Timer)});
  send(fw::Command::TelemetryConfig, Raw{10});  // every 10 ms of controller time
  int telemetry = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  can::BusFrame f;
  while (telemetry < 20 && std::chrono::steady_clock::now() < until &&
         bus->receive(f, std::chrono::milliseconds(500))) {
    fw::DecodedFrame d;
    if (fw::decode(f.frame, s.node_id, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<std::uint8_t>(fw::Command::Heartbeat)) {
      EXPECT_EQ(d.integer(fw::signal::Heartbeat::fault), 0);
      EXPECT_EQ(d.integer(fw::signal::Heartbeat::rejected_frames), 1);  // the first BoardClock
    }
    if (fw::decode(f.frame, s.node_id, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<std::uint8_t>(fw::Command::ControllerTelemetry)) {
      ++telemetry;
    }
  }
  EXPECT_GE(telemetry, 20) << "the tick did not step the drive";
}

TEST(TargetImage, TheTimerTickPacesTheStepOnBoardClockTimer) {
  for (const Machine& m : kMachines) {
    expect_the_timer_tick_paces_the_step(m);
  }
}

}  // namespace
}  // namespace slimo
