// The CAN protocol: the committed tables, DBCs and references are what the generator writes
// from the two definitions (host <-> drive, SIL bridge), whose commands are disjoint; the
// fault codes and drive states are the firmware's; the codec round-trips every message and
// refuses every malformed frame with its reason, bad definitions fail with file and line,
// and canmatrix decodes our frames through our DBCs.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "can/protocol_catalog.hpp"
#include "can/protocol_source.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "firmware/supervisor.hpp"
#include "parameters/toml_reader.hpp"
#include "tests/support/protocol_values.hpp"
#include "tests/support/run_slimo.hpp"
#include "tests/support/source_paths.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
using fw::Command;
using fw::FrameStatus;
using testing::raw_values;

const std::filesystem::path kSource = SLIMO_SOURCE_DIR;
const std::filesystem::path kOut = SLIMO_TEST_OUTPUT_DIR;
using testing::kProtocolDir;

// A definition, its committed outputs and the firmware tables compiled from them.
struct Definition {
  std::string toml, tables, dbc, markdown;
  const fw::ProtocolDefinition& compiled;
};
const std::array<Definition, 2> kDefinitions{
    Definition{"protocol.toml", "protocol_tables.hpp", "slimo.dbc", "protocol.md", fw::kProtocol},
    Definition{"sil_bridge.toml", "sil_bridge_tables.hpp", "sil_bridge.dbc", "sil_bridge.md",
               fw::sil_bridge::kProtocol}};

TEST(Protocol, CommittedFilesAreWhatTheGeneratorWritesInOneRun) {
  for (const auto& d : kDefinitions) {
    const auto out = kOut / ("generated_" + d.toml);
    std::filesystem::create_directories(out);
    const auto run = testing::run_command(fmt::format(
        "{} {} {} {} {}", SLIMO_PROTOCOL_GEN, (kProtocolDir / d.toml).string(),
        (out / d.tables).string(), (out / d.dbc).string(), (out / d.markdown).string()));
    ASSERT_EQ(run.status, 0) << run.err;
    for (const auto& file : {d.tables, d.dbc, d.markdown}) {
      EXPECT_EQ(testing::slurp(out / file), testing::slurp(kProtocolDir / file))
          << file << " is out of date: regenerate with cmake --build build --target protocol";
    }
  }
}

TEST(Protocol, SlimoPrintsTheSameTablesAndDbcs) {
  for (const auto& d : kDefinitions) {
    const auto tables = testing::run_slimo("can tables " + (kProtocolDir / d.toml).string());
    ASSERT_EQ(tables.status, 0) << tables.err;
    EXPECT_EQ(tables.out, testing::slurp(kProtocolDir / d.tables));
  }
  const auto dbc = testing::run_slimo("can dbc");
  EXPECT_EQ(dbc.out, testing::slurp(kProtocolDir / "slimo.dbc"));
  const auto bridge = testing::run_slimo("can dbc --sil-bridge");
  EXPECT_EQ(bridge.out, testing::slurp(kProtocolDir / "sil_bridge.dbc"));
  const auto r = testing::run_slimo("can dbc --node 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("BO_ 66 PositionSetpoint: 4 Host"), std::string::npos);  // 2*32 + 2
}

// The image carries the codec's data only: no description, unit or name string of the
// definitions is in the tables the firmware compiles (the names are C++ identifiers).
TEST(Protocol, TheFirmwareTablesHoldNoDescriptionsUnitsOrNames) {
  EXPECT_EQ(testing::slurp(kProtocolDir / "protocol_definition.hpp").find("const char*"),
            std::string::npos);  // the tables' types have no room for text
  for (const auto& d : kDefinitions) {
    const std::string tables = testing::slurp(kProtocolDir / d.tables);
    for (const auto& m : can::read_protocol(kProtocolDir / d.toml).messages) {
      EXPECT_EQ(tables.find('"' + m.name + '"'), std::string::npos) << m.name;
      EXPECT_TRUE(m.comment.empty() || tables.find(m.comment) == std::string::npos) << m.name;
      for (const auto& s : m.signals) {
        EXPECT_TRUE(s.comment.empty() || tables.find(s.comment) == std::string::npos) << s.name;
        EXPECT_TRUE(s.unit.empty() || tables.find('"' + s.unit + '"') == std::string::npos)
            << s.name;
      }
    }
  }
}

// The bus carries both definitions: a command of one must not be the other's.
TEST(Protocol, TheTwoDefinitionsCommandsAreDisjoint) {
  std::set<int> commands;
  std::size_t messages = 0;
  for (const auto& d : kDefinitions) {
    for (const auto& m : can::read_protocol(kProtocolDir / d.toml).messages) {
      EXPECT_TRUE(commands.insert(m.command).second) << d.toml << ": " << m.name;
      ++messages;
    }
  }
  EXPECT_EQ(messages, 30U);
  for (std::uint8_t c = 0; c < fw::kCommandCount; ++c) {  // and so the compiled tables
    EXPECT_FALSE(fw::message_in(fw::kProtocol, c) != nullptr &&
                 fw::message_in(fw::sil_bridge::kProtocol, c) != nullptr)
        << "command " << int{c};
  }
}

// The heartbeat's value tables are firmware::FaultCode and firmware::DriveState: the
// generated tables make the compiler check each name's value (static_assert), and here the
// firmware names no value the definition lacks.
void expect_values_are_the_firmwares(const std::string& signal, const std::string& firmware_enum,
                                     const std::function<bool(std::uint8_t)>& firmware_names) {
  const can::ProtocolSource p = can::read_protocol(kProtocolDir / "protocol.toml");
  const can::SignalSource* s = p.message(static_cast<int>(Command::Heartbeat))->signal(signal);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->firmware_enum, firmware_enum);
  std::set<std::int64_t> defined, named;
  for (const auto& [v, name] : s->values) {
    defined.insert(v);
  }
  for (int v = 0; v <= 255; ++v) {
    if (firmware_names(static_cast<std::uint8_t>(v))) {
      named.insert(v);
    }
  }
  EXPECT_EQ(defined, named) << signal;
}

TEST(Protocol, FaultCodesAndDriveStatesAreTheFirmwares) {
  expect_values_are_the_firmwares("fault", "firmware::FaultCode", [](std::uint8_t v) {
    return !name_of(static_cast<firmware::FaultCode>(v)).empty();
  });
  expect_values_are_the_firmwares("state", "firmware::DriveState", [](std::uint8_t v) {
    return !name_of(static_cast<firmware::DriveState>(v)).empty();
  });
}

TEST(Protocol, EveryMessageOfBothDefinitionsRoundTripsAtItsLimitsAndInBetween) {
  std::mt19937 rng(7);
  for (const auto& def : kDefinitions) {
    for (std::uint8_t k = 0; k < def.compiled.message_count; ++k) {
      const auto& m = def.compiled.messages[k];
      const can::MessageSource& source = can::source_of(m);
      ASSERT_EQ(source.signals.size(), m.signal_count) << source.name;
      for (int pick = 0; pick < 50; ++pick) {
        const auto raw = raw_values(m, rng, pick);
        fw::CanFrame f;
        ASSERT_TRUE(fw::encode_raw(&m, 5, raw, f)) << source.name;
        EXPECT_EQ(f.id, 5U * 32U + m.command);
        EXPECT_EQ(f.length, m.length);
        fw::DecodedFrame d;
        ASSERT_EQ(can::decode_bus(f, 5, d), FrameStatus::Accepted) << source.name;
        EXPECT_EQ(d.message, &m);
        for (std::uint8_t j = 0; j < m.signal_count; ++j) {
          EXPECT_EQ(d.integer(j), raw[j]) << source.name << "." << source.signals[j].name;
        }
      }
    }
  }
}

TEST(Protocol, LittleEndianScaledIntegers) {
  std::array<std::int64_t, fw::kMaxSignals> raw{};
  const auto& telemetry = *fw::message_of(Command::Telemetry);
  raw[fw::signal::Telemetry::position] = fw::raw_of(telemetry.signals[0], 25.0F);
  raw[fw::signal::Telemetry::speed] = fw::raw_of(telemetry.signals[1], 1.0F);
  raw[fw::signal::Telemetry::current_reference] = fw::raw_of(telemetry.signals[2], -1.0F);
  fw::CanFrame f;
  ASSERT_TRUE(fw::encode_raw(Command::Telemetry, 1, raw, f));
  const std::array<std::uint8_t, 8> wire = {0x40, 0x78, 0x7D, 0x01, 0x10, 0x27, 0xF0, 0xD8};
  EXPECT_EQ(f.data, wire);  // 25e6, 10000, -10000 little-endian
  fw::DecodedFrame d;
  ASSERT_EQ(fw::decode(f, 1, d), FrameStatus::Accepted);
  EXPECT_FLOAT_EQ(d.value(fw::signal::Telemetry::position), 25.0F);
  EXPECT_FLOAT_EQ(d.value(fw::signal::Telemetry::current_reference), -1.0F);
}

TEST(Protocol, MalformedFramesAreRefusedWithTheirReason) {
  fw::CanFrame ok;
  ASSERT_TRUE(fw::encode_raw(Command::DriveCommand, 1, {1}, ok));
  fw::DecodedFrame d;
  const auto with = [&](auto change) {
    fw::CanFrame f = ok;
    change(f);
    return fw::decode(f, 1, d);
  };
  EXPECT_EQ(fw::decode(ok, 2, d), FrameStatus::NotForThisNode);
  EXPECT_EQ(with([](auto& f) { f.length = 2; }), FrameStatus::WrongLength);
  EXPECT_EQ(with([](auto& f) { f.id = fw::frame_id(1, 30); }), FrameStatus::UnknownCommand);
  // A SIL bridge frame is not the drive protocol's, but the bus decodes it.
  fw::CanFrame sample;
  ASSERT_TRUE(fw::encode_raw(fw::sil_bridge::SilBridgeCommand::SilSample, 1, {1, 2, 3, 4}, sample));
  EXPECT_EQ(fw::decode(sample, 1, d), FrameStatus::UnknownCommand);
  EXPECT_EQ(can::decode_bus(sample, 1, d), FrameStatus::Accepted);
  EXPECT_EQ(d.message, fw::message_of(fw::sil_bridge::SilBridgeCommand::SilSample));
  EXPECT_EQ(with([](auto& f) { f.extended = true; }), FrameStatus::NotProtocol);
  EXPECT_EQ(with([](auto& f) { f.remote = true; }), FrameStatus::NotProtocol);
  EXPECT_EQ(with([](auto& f) { f.error = true; }), FrameStatus::NotProtocol);
  EXPECT_EQ(with([](auto& f) { f.data[0] = 0; }), FrameStatus::OutOfRange);  // action 1..4
  EXPECT_EQ(with([](auto& f) { f.data[0] = 5; }), FrameStatus::OutOfRange);
  fw::CanFrame untouched = ok;
  EXPECT_FALSE(fw::encode_raw(Command::DriveCommand, 1, {9}, untouched));
  EXPECT_EQ(untouched, ok);
}

TEST(Protocol, RandomFramesNeverDecodeOutsideTheirDefinition) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  int accepted = 0;
  for (int n = 0; n < 100000; ++n) {
    fw::CanFrame f;
    f.id = static_cast<std::uint32_t>(byte(rng) % 64) << 5 |
           static_cast<std::uint32_t>(byte(rng) % 32);
    f.length = static_cast<std::uint8_t>(byte(rng) % 9);
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    fw::DecodedFrame d;
    if (can::decode_bus(f, fw::node_of(f.id), d) != FrameStatus::Accepted) {
      continue;
    }
    ++accepted;
    ASSERT_EQ(d.message->length, f.length);
    for (std::uint8_t k = 0; k < d.message->signal_count; ++k) {
      ASSERT_GE(d.integer(k), d.message->signals[k].raw_min);
      ASSERT_LE(d.integer(k), d.message->signals[k].raw_max);
    }
  }
  EXPECT_GT(accepted, 0);
}

void expect_definition_error(const std::string& name, const std::string& text,
                             const std::string& message) {
  const auto path = kOut / name;
  std::ofstream(path) << "[protocol]\nname = \"t\"\nversion = 1\nbitrate = 500000\nnodes = "
                         "[\"Host\", \"Drive\"]\n"
                      << text;
  try {
    (void)can::read_protocol(path);
    ADD_FAILURE() << name << " was accepted";
  } catch (const parameters::ParameterFileError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

constexpr const char* kMessage =
    "[[message]]\nname = \"A\"\ncommand = 1\nlength = 2\nsender = \"Host\"\nreceivers = "
    "[\"Drive\"]\n";

TEST(Protocol, BadDefinitionsNameTheFileAndLine) {
  expect_definition_error("overlap.toml",
                          std::string(kMessage) +
                              "signals = [{ name = \"x\", start = 0, bits = 8, min = 0, max = 1 "
                              "}, { name = \"y\", start = 4, bits = 8, min = 0, max = 1 }]\n",
                          "overlap.toml:6: message A: signal y overlaps another");
  expect_definition_error(
      "outside.toml",
      std::string(kMessage) +
          "signals = [{ name = \"x\", start = 12, bits = 8, min = 0, max = 1 }]\n",
      "signal x (bits 12..19) lies outside its 2 bytes");
  expect_definition_error(
      "range.toml",
      std::string(kMessage) +
          "signals = [{ name = \"x\", start = 0, bits = 8, scale = 0.1, min = 0, max = 30 }]\n",
      "does not fit unsigned 8 bits");
  expect_definition_error("key.toml", std::string(kMessage) + "colour = 1\nsignals = []\n",
                          "key.toml:12: unknown key 'colour' in [message]");
  expect_definition_error(
      "node.toml",
      "[[message]]\nname = \"A\"\ncommand = 1\nlength = 1\nsender = \"Plc\"\nreceivers = "
      "[\"Drive\"]\nsignals = []\n",
      "unknown node 'Plc'");
  expect_definition_error("twice.toml",
                          std::string(kMessage) + "signals = []\n" + kMessage + "signals = []\n",
                          "is used twice");
  expect_definition_error(
      "timing.toml",
      std::string(kMessage) +
          "signals = [{ name = \"x\", start = 0, bits = 8, min = 0, max = 1, timing = 1 }]\n",
      "timing.toml:12: 'timing' in message A signal must be true or false");
  expect_definition_error(
      "enum.toml",
      std::string(kMessage) +
          "signals = [{ name = \"x\", start = 0, bits = 8, min = 0, max = 1, "
          "values = { 0 = \"Off\" }, enum = \"firmware::X\" }]\n",
      "enum.toml:12: message A signal x: 'enum' needs 'enum_header' and 'values'");
  expect_definition_error(
      "quantity.toml",
      std::string(kMessage) +
          "signals = [{ name = \"x\", start = 0, bits = 8, min = 0, max = 1, unit = \"p.u.\" }]\n",
      "quantity.toml:12: message A signal x: a \"p.u.\" signal needs its 'quantity' (position, "
      "speed, current_reference, current, set_point)");
  expect_definition_error(
      "not_per_unit.toml",
      std::string(kMessage) +
          "signals = [{ name = \"x\", start = 0, bits = 8, min = 0, max = 1, "
          "unit = \"ms\", quantity = \"speed\" }]\n",
      "not_per_unit.toml:12: message A signal x: 'quantity' = 'speed': a \"p.u.\" signal's "
      "quantity is one of position, speed, current_reference, current, set_point");
}

// "Message.signal" of every signal of every definition that `marked` says.
std::vector<std::string> signals_marked(bool can::SignalSource::*marked) {
  std::vector<std::string> names;
  for (const auto& d : kDefinitions) {
    for (const auto& m : can::read_protocol(kProtocolDir / d.toml).messages) {
      for (const auto& s : m.signals) {
        if (s.*marked) {
          names.push_back(m.name + "." + s.name);
        }
      }
    }
  }
  return names;
}

// The step's duration is the processor's, not the control law's: the definitions say so, and
// those are the only such signals.
TEST(Protocol, OnlyTheStepDurationsAreProcessorTiming) {
  EXPECT_EQ(signals_marked(&can::SignalSource::processor_timing),
            (std::vector<std::string>{"ControllerTelemetry.step_time", "SilDac.step_ticks"}));
}

// The counts of every sender's refused frames are the only signals a replay cannot reproduce
// from the run's own frames: the definitions mark them, and nothing else.
TEST(Protocol, OnlyTheRefusedFrameCountsCountOtherSenders) {
  EXPECT_EQ(signals_marked(&can::SignalSource::counts_other_senders),
            (std::vector<std::string>{"Heartbeat.rejected_frames", "Heartbeat.rejected_reasons"}));
}

TEST(Protocol, CanmatrixDecodesOurFramesThroughOurDbcs) {
  std::mt19937 rng(3);
  for (const auto& def : kDefinitions) {
    nlohmann::json cases = nlohmann::json::array();
    for (std::uint8_t k = 0; k < def.compiled.message_count; ++k) {
      const auto& m = def.compiled.messages[k];
      const can::MessageSource& source = can::source_of(m);
      for (int pick = 0; pick < 3; ++pick) {
        fw::CanFrame f;
        ASSERT_TRUE(fw::encode_raw(&m, 1, raw_values(m, rng, pick), f));
        fw::DecodedFrame d;
        ASSERT_EQ(can::decode_bus(f, 1, d), FrameStatus::Accepted);
        nlohmann::json values = nlohmann::json::object();    // a request may carry none
        for (std::uint8_t j = 0; j < m.signal_count; ++j) {  // exact, in double
          const can::SignalSource& s = source.signals[j];
          values[s.name] = static_cast<double>(d.integer(j)) * s.scale + s.offset;
        }
        std::string hex;
        for (std::uint8_t b = 0; b < f.length; ++b) {
          hex += fmt::format("{:02X}", f.data[b]);
        }
        cases.push_back({{"id", f.id}, {"data", hex}, {"values", values}});
      }
    }
    const auto file = kOut / ("canmatrix_cases_" + def.dbc + ".json");
    std::ofstream(file) << cases.dump();
    const std::string command = "/usr/bin/python3 "  // Debian's, where python3-canmatrix is
                                + (kSource / "tests/can/decode_with_canmatrix.py").string() + " " +
                                (kProtocolDir / def.dbc).string() + " " + file.string();
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
  }
}

}  // namespace
}  // namespace slimo
