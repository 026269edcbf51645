// The DBC reader: the generated DBCs read back as the definitions they were written from (for
// any node), the statements that change no value skipped, and every line it cannot decode
// exactly refused with its file and line.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "can/dbc_reader.hpp"
#include "can/dbc_writer.hpp"
#include "can/protocol_catalog.hpp"
#include "firmware/protocol/protocol_definition.hpp"
#include "tests/support/can_frames.hpp"
#include "tests/support/source_paths.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
using testing::frame;

using testing::kProtocolDir;

void expect_same_signal(const can::SignalSource& read, const can::SignalSource& written,
                        const std::string& where) {
  EXPECT_EQ(read.name, written.name) << where;
  EXPECT_EQ(read.start, written.start) << where;
  EXPECT_EQ(read.bits, written.bits) << where;
  EXPECT_EQ(read.is_signed, written.is_signed) << where;
  EXPECT_EQ(read.scale, written.scale) << where;  // exact: the writer prints the shortest form
  EXPECT_EQ(read.offset, written.offset) << where;
  EXPECT_EQ(read.min, written.min) << where;
  EXPECT_EQ(read.max, written.max) << where;
  EXPECT_EQ(read.unit, written.unit) << where;
  EXPECT_EQ(read.values, written.values) << where;
}

// Every message of p, at its id for node_id, as db holds it.
void expect_definition(const can::DbcDatabase& db, const can::ProtocolSource& p,
                       std::uint8_t node_id) {
  for (const auto& m : p.messages) {
    const auto* read =
        db.find(frame(fw::frame_id(node_id, static_cast<std::uint8_t>(m.command)), {}));
    ASSERT_NE(read, nullptr) << m.name;
    EXPECT_EQ(read->definition.name, m.name);
    EXPECT_EQ(read->definition.length, m.length) << m.name;
    EXPECT_EQ(read->definition.sender, m.sender) << m.name;
    ASSERT_EQ(read->definition.signals.size(), m.signals.size()) << m.name;
    for (std::size_t k = 0; k < m.signals.size(); ++k) {
      expect_same_signal(read->definition.signals[k], m.signals[k], m.name);
    }
  }
}

TEST(DbcReader, TheCommittedDbcsReadBackAsTheirDefinitions) {
  const auto db =
      can::read_dbc_files({kProtocolDir / "slimo.dbc", kProtocolDir / "sil_bridge.dbc"});
  EXPECT_EQ(db.messages.size(),
            can::drive_protocol().messages.size() + can::sil_bridge_protocol().messages.size());
  expect_definition(db, can::drive_protocol(), 1);
  expect_definition(db, can::sil_bridge_protocol(), 1);
}

TEST(DbcReader, ADbcWrittenForAnotherNodeHasThatNodesIds) {
  can::DbcDatabase db;
  can::read_dbc_text(can::dbc_text(can::drive_protocol(), 5), "node5.dbc", db);
  expect_definition(db, can::drive_protocol(), 5);
  EXPECT_EQ(db.find(frame(fw::frame_id(1, 3), {})), nullptr);
}

TEST(DbcReader, ExtendedIdsRemoteFramesAndSkippedStatements) {
  can::DbcDatabase db;
  can::read_dbc_text(
      "VERSION \"\"\r\n"
      "NS_ :\n\tCM_\n\tSIG_VALTYPE_\n\n"
      "BS_:\nBU_: A B\n"
      "BO_ 2147483948 Ext: 2 A\n"  // bit 31: the extended id 0x12C
      " SG_ level : 0|12@1- (0.5,-1) [0|0] \"V, peak\" B,Vector__XXX\n"
      "BO_ 300 Std: 1 A\n"
      "CM_ BO_ 300 \"a comment; with a semicolon\n and a second line\";\n"
      "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n"
      "VAL_ 2147483948 level 0 \"Zero\" -1 \"Minus one\" ;\n",
      "mixed.dbc", db);
  ASSERT_EQ(db.messages.size(), 2U);
  const auto* ext = db.find(frame(0x12C, {0, 0}, true));
  ASSERT_NE(ext, nullptr);
  EXPECT_EQ(ext->definition.name, "Ext");
  EXPECT_EQ(ext->source, "mixed.dbc:8");
  const auto& level = ext->definition.signals.at(0);
  EXPECT_TRUE(level.is_signed);
  EXPECT_EQ(level.scale, 0.5);
  EXPECT_EQ(level.offset, -1.0);
  EXPECT_EQ(level.unit, "V, peak");
  EXPECT_EQ(level.values,
            (std::vector<std::pair<std::int64_t, std::string>>{{0, "Zero"}, {-1, "Minus one"}}));
  const auto* standard = db.find(frame(0x12C, {0}));  // 300: the standard id of another frame
  ASSERT_NE(standard, nullptr);
  EXPECT_EQ(standard->definition.name, "Std");
  EXPECT_EQ(db.find(testing::remote(300, 1)), nullptr);
  EXPECT_EQ(db.find(frame(0x12D, {0})), nullptr);
}

struct Refusal {
  std::string text;
  std::string says;  // the whole message begins with "bad.dbc:LINE: "
};

TEST(DbcReader, WhatItCannotDecodeExactlyIsRefusedAtItsLine) {
  const std::string bo = "BO_ 32 M: 8 Host\n";
  const std::vector<Refusal> cases{
      {bo + " SG_ a : 0|8@0+ (1,0) [0|0] \"\" X\n", "bad.dbc:2: a: big-endian (@0)"},
      {bo + " SG_ a M : 0|8@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:2: a: multiplexed signals"},
      {bo + " SG_ a m1 : 0|8@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:2: a: multiplexed signals"},
      {bo + " SG_ a : 60|8@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:2: a: bits 60 to 67 are outside"},
      {bo + " SG_ a : 0|64@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:2: a: 64 bits"},
      {bo + " SG_ a : 0|0@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:2: a: 0 bits"},
      {bo + " SG_ a : 0|8@1+ (0,0) [0|0] \"\" X\n", "bad.dbc:2: a: the factor is 0"},
      {bo + " SG_ a : 0|8@1+ (x,0) [0|0] \"\" X\n", "bad.dbc:2: the factor 'x' is not a finite"},
      {bo + " SG_ a : 0|8@1+ (1,0) [0|nan] \"\" X\n", "bad.dbc:2: the maximum 'nan'"},
      {bo + " SG_ a : 0|8@1+ (1,0) [0|0] X\n", "bad.dbc:2: expected the unit in double quotes"},
      {bo + " SG_ a : 0|8@1+ (1,0 [0|0] \"\" X\n", "bad.dbc:2: expected ')'"},
      {bo + " SG_ a : -1|8@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:2: the start bit '-1'"},
      {bo + " SG_ a : 0|8@1+ (1,0) [0|0] \"\" X\n SG_ a : 8|8@1+ (1,0) [0|0] \"\" X\n",
       "bad.dbc:3: a: a second signal of that name in M"},
      {" SG_ a : 0|8@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:1: SG_ outside a message"},
      {bo + "\n SG_ a : 0|8@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:3: SG_ outside a message"},
      {"BO_ 32 M: 12 Host\n", "bad.dbc:1: 12 data bytes: CAN FD is not supported"},
      {"BO_ 2048 M: 1 Host\n", "bad.dbc:1: id 2048 is beyond an 11-bit standard id"},
      {"BO_ 4294967295 M: 1 Host\n", "bad.dbc:1: id 4294967295 is beyond a 29-bit extended id"},
      {"BO_ 32 M 1 Host\n", "bad.dbc:1: expected ':' in BO_"},
      {"BO_ 32 M: 1 Host extra\n", "bad.dbc:1: unexpected text after BO_"},
      {bo + "BO_ 32 N: 1 Host\n", "bad.dbc:2: BO_ 32 N has the id of M at bad.dbc:1"},
      {bo + "VAL_ 32 b 0 \"Zero\" ;\n", "bad.dbc:2: VAL_ 32 b: no such signal"},
      {bo + " SG_ a : 0|8@1+ (1,0) [0|0] \"\" X\nVAL_ 32 a 0 \"Zero\"\n",
       "bad.dbc:3: VAL_ is not closed with ';'"},
      {bo + "CM_ \"open;\n", "bad.dbc:2: CM_ is not closed with ';'"},
      {bo + "SIG_VALTYPE_ 32 a : 1;\n", "bad.dbc:2: SIG_VALTYPE_: float signals"},
      {bo + "SG_MUL_VAL_ 32 a m 0-1;\n", "bad.dbc:2: SG_MUL_VAL_: multiplexed signals"},
      {"(0000000000.000000) can0 020#01\n", "bad.dbc:1: unknown statement '(0000000000.000000)'"},
      {"VERSION \"\"\n", "bad.dbc:1: no message (BO_) in the file"},
  };
  for (const auto& c : cases) {
    can::DbcDatabase db;
    try {
      can::read_dbc_text(c.text, "bad.dbc", db);
      ADD_FAILURE() << "read: " << c.text;
    } catch (const can::DbcError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.says, 0), 0U) << e.what() << "\n  for " << c.text;
    }
  }
}

TEST(DbcReader, TwoFilesDefiningOneIdAreRefused) {
  const auto twice = kProtocolDir / "slimo.dbc";
  try {
    (void)can::read_dbc_files({twice, twice});
    ADD_FAILURE() << "read slimo.dbc twice";
  } catch (const can::DbcError& e) {
    EXPECT_NE(std::string(e.what()).find("slimo.dbc:14: BO_ 32 DriveCommand has the id of "
                                         "DriveCommand at " +
                                         twice.string() + ":14"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)can::read_dbc_files({"no/such.dbc"}), std::invalid_argument);
}

}  // namespace
}  // namespace slimo
