// Decoding logs: the built-in definitions (through the firmware's codec) and the generated DBCs
// (through the DBC reader) decode every message alike; a frame no definition has is unknown
// with its reason and no signal; a log's bad lines are counted and the first ones listed.
#include <random>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "can/log_decoder.hpp"
#include "can/protocol_catalog.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "tests/support/can_frames.hpp"
#include "tests/support/protocol_values.hpp"
#include "tests/support/source_paths.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
using testing::frame;

using testing::kProtocolDir;

const can::DbcDatabase& generated_dbcs() {
  static const can::DbcDatabase db =
      can::read_dbc_files({kProtocolDir / "slimo.dbc", kProtocolDir / "sil_bridge.dbc"});
  return db;
}

void expect_alike(const can::FrameDecoding& a, const can::FrameDecoding& b) {
  ASSERT_NE(a.message, nullptr) << a.unknown;
  ASSERT_NE(b.message, nullptr) << b.unknown;
  EXPECT_EQ(a.message->name, b.message->name);
  EXPECT_EQ(a.message->sender, b.message->sender);
  ASSERT_EQ(a.signals.size(), b.signals.size()) << a.message->name;
  for (std::size_t k = 0; k < a.signals.size(); ++k) {
    const auto& x = a.signals[k];
    const auto& y = b.signals[k];
    EXPECT_EQ(x.definition->name, y.definition->name) << a.message->name;
    EXPECT_EQ(x.raw, y.raw) << x.definition->name;
    EXPECT_EQ(x.value, y.value) << x.definition->name;  // exact: one arithmetic
    EXPECT_EQ(x.definition->unit, y.definition->unit) << x.definition->name;
    EXPECT_EQ(x.definition->values, y.definition->values) << x.definition->name;
  }
}

TEST(LogDecoder, TheBuiltInDefinitionsAndTheGeneratedDbcsDecodeEveryMessageAlike) {
  const can::FrameDecoder builtin = can::builtin_decoder(1);
  const can::FrameDecoder dbc = can::dbc_decoder(generated_dbcs());
  std::mt19937 rng(11);
  for (const fw::ProtocolDefinition* p : {&fw::kProtocol, &fw::sil_bridge::kProtocol}) {
    for (std::uint8_t k = 0; k < p->message_count; ++k) {
      const auto& m = p->messages[k];
      for (int pick = 0; pick < 20; ++pick) {
        fw::CanFrame f;
        ASSERT_TRUE(fw::encode_raw(&m, 1, testing::raw_values(m, rng, pick), f));
        const can::FrameDecoding ours = builtin(f);
        expect_alike(ours, dbc(f));
        EXPECT_EQ(ours.message, &can::source_of(m));
      }
    }
  }
}

// --units si converts what the definitions call per-unit, by DBC as by them: a DBC signal
// takes the quantity of the built-in signal of its message and name, and only a "p.u." one.
TEST(LogDecoder, EveryPerUnitSignalHasItsQuantityAndADbcsTheBuiltInOne) {
  std::size_t per_unit = 0;
  for (const auto& m : generated_dbcs().messages) {
    for (const auto& s : m.definition.signals) {
      EXPECT_EQ(s.quantity, can::SignalQuantity::none) << "a DBC has no quantity of its own";
      const can::SignalQuantity q = can::quantity_of(m.definition, s);
      EXPECT_EQ(q != can::SignalQuantity::none, s.unit == "p.u.")
          << m.definition.name << "." << s.name;
      per_unit += q != can::SignalQuantity::none ? 1 : 0;
    }
  }
  EXPECT_EQ(per_unit, 16U);
  can::SignalSource renamed;  // another DBC's p.u. signal that slimo does not define stays so
  renamed.name = "position_of_something_else";
  renamed.unit = "p.u.";
  can::MessageSource telemetry;
  telemetry.name = "Telemetry";
  EXPECT_EQ(can::quantity_of(telemetry, renamed), can::SignalQuantity::none);
}

TEST(LogDecoder, PhysicalValuesAreTheDecimalsOfTheWire) {
  const can::FrameDecoding d = can::builtin_decoder(1)(
      frame(fw::frame_id(1, 3), {0xB6, 0x02, 0, 0, 0xD2, 0x04, 0xF0, 0xD8}));  // Telemetry
  ASSERT_NE(d.message, nullptr) << d.unknown;
  ASSERT_EQ(d.signals.size(), 3U);
  EXPECT_EQ(d.signals[0].value, 0.000694);  // 694 at 1e-6: the double nearest the decimal
  EXPECT_EQ(d.signals[1].value, 0.1234);
  EXPECT_EQ(d.signals[2].value, -1.0);
  EXPECT_EQ(d.signals[0].definition->unit, "p.u.");
  const can::FrameDecoding heartbeat =
      can::builtin_decoder(1)(frame(fw::frame_id(1, 1), {2, 3, 0, 0, 0, 0}));
  ASSERT_NE(heartbeat.message, nullptr) << heartbeat.unknown;
  ASSERT_NE(heartbeat.signals[1].definition->value_name(heartbeat.signals[1].raw), nullptr);
  EXPECT_EQ(*heartbeat.signals[1].definition->value_name(3), "LoadEncoderJump");
  EXPECT_EQ(heartbeat.signals[1].definition->value_name(200), nullptr);
}

void expect_unknown(const can::FrameDecoding& d, const std::string& says) {
  EXPECT_EQ(d.message, nullptr) << says;
  EXPECT_TRUE(d.signals.empty()) << says;
  EXPECT_EQ(d.unknown, says);
}

TEST(LogDecoder, AFrameNoDefinitionHasIsUnknownWithItsReasonNeverHalfDecoded) {
  const can::FrameDecoder builtin = can::builtin_decoder(1);
  const can::FrameDecoder dbc = can::dbc_decoder(generated_dbcs());
  const auto foreign = frame(fw::frame_id(5, 3), {0, 0, 0, 0, 0, 0, 0, 0});
  expect_unknown(builtin(foreign), "the id of node 5, not of node 1 (--node)");
  expect_unknown(dbc(foreign), "no message of the DBC files has this id");
  const auto short_telemetry = frame(fw::frame_id(1, 3), {1, 2, 3});
  expect_unknown(builtin(short_telemetry), "3 data bytes, Telemetry has 8");
  expect_unknown(dbc(short_telemetry), "3 data bytes, Telemetry has 8");
  const auto bad_action = frame(fw::frame_id(1, 0), {9});  // DriveCommand: 1..4
  expect_unknown(builtin(bad_action), "DriveCommand: a value outside its range");
  expect_unknown(dbc(bad_action), "DriveCommand: action = 9 outside [1, 4]");
  expect_unknown(builtin(frame(fw::frame_id(1, 31), {})), "no message has command 31");
  expect_unknown(builtin(frame(fw::frame_id(1, 3), {}, true)),
                 "an extended frame: the protocol has standard data frames only");
  expect_unknown(builtin(testing::remote(fw::frame_id(1, 3), 8)),
                 "a remote frame: the protocol has standard data frames only");
  expect_unknown(dbc(testing::remote(fw::frame_id(1, 3), 8)),
                 "a remote frame: a DBC describes data frames only");
  auto error = frame(0x80, {0, 0, 0, 0, 0, 0, 0, 0});
  error.error = true;
  expect_unknown(dbc(error), "an error frame: a DBC describes data frames only");
}

TEST(LogDecoder, ALogIsCountedLineByLineAndItsFirstBadLinesListed) {
  std::string text = "(0000000000.000000) can0 028#00\n\n";  // ParameterRead index 0
  for (int k = 0; k < 25; ++k) {
    text += fmt::format("(0000000000.00{:04}) can0 02Z#00\n", k);
  }
  text += "(0000000000.100000) can0 0A3#1122\n";  // another node's
  std::istringstream in(text);
  const can::DecodedLog log = can::decode_log(in, "garbled.log", can::builtin_decoder(1));
  EXPECT_EQ(log.lines, 28U);
  ASSERT_EQ(log.frames.size(), 2U);
  EXPECT_EQ(log.frames[0].line, 1U);
  EXPECT_EQ(log.frames[1].line, 28U);
  EXPECT_EQ(log.decoded, 1U);
  EXPECT_EQ(log.unknown, 1U);
  EXPECT_EQ(log.rejected[can::Rejection::bad_id], 25U);
  EXPECT_EQ(log.rejected.total(), 25U);
  ASSERT_EQ(log.first_rejected.size(), can::kListedRejections);
  EXPECT_EQ(log.first_rejected.front().line, 3U);
  EXPECT_EQ(log.first_rejected.back().line, 3U + can::kListedRejections - 1);
  EXPECT_EQ(log.first_rejected.front().error.reason, can::Rejection::bad_id);
  EXPECT_FALSE(log.complete());
  EXPECT_THROW((void)can::decode_log_file("no/such.log", can::builtin_decoder(1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace slimo
