// The firmware's SLCAN (Lawicel ASCII) codec: exact lines for known frames, round trips of
// every frame format and DLC at the boundary ids, each rejection reason with a malformed line,
// resynchronisation after garbage and over-long lines, byte-wise and buffer-wise feeding alike,
// the commands slcand and python-can send, and the node's replies.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/protocol/slcan.hpp"
#include "tests/support/can_frames.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
using fw::SlcanKind;
using fw::SlcanReject;

std::string encode(const fw::CanFrame& f) {
  std::array<char, fw::kSlcanMaxLine> out{};
  return {out.data(), fw::encode_slcan(f, out)};
}

fw::SlcanLine parse(std::string_view content) {
  return fw::parse_slcan_line(std::span<const char>(content.data(), content.size()));
}

// Every line a decoder yields for the bytes, fed one at a time.
std::vector<fw::SlcanLine> decode_bytewise(fw::SlcanDecoder& d, std::string_view bytes) {
  std::vector<fw::SlcanLine> lines;
  for (const char c : bytes) {
    if (auto line = d.feed(c)) {
      lines.push_back(*line);
    }
  }
  return lines;
}

// The same, fed as spans of at most `chunk` bytes.
std::vector<fw::SlcanLine> decode_spans(fw::SlcanDecoder& d, std::string_view bytes,
                                        std::size_t chunk) {
  std::vector<fw::SlcanLine> lines;
  while (!bytes.empty()) {
    const std::string_view piece = bytes.substr(0, chunk);
    std::span<const char> rest(piece.data(), piece.size());
    while (!rest.empty()) {
      std::optional<fw::SlcanLine> line;
      const std::size_t used = d.feed(rest, line);
      if (used == 0) {
        ADD_FAILURE() << "fed bytes, consumed none";
        return lines;
      }
      rest = rest.subspan(used);
      if (line) {
        lines.push_back(*line);
      } else {
        EXPECT_TRUE(rest.empty()) << "consumed bytes without completing a line, and stopped";
      }
    }
    bytes.remove_prefix(piece.size());
  }
  return lines;
}

bool same(const fw::SlcanLine& a, const fw::SlcanLine& b) {
  return a.kind == b.kind && a.reason == b.reason && a.frame == b.frame &&
         a.has_timestamp == b.has_timestamp && a.timestamp_ms == b.timestamp_ms &&
         a.command == b.command && a.argument == b.argument && a.letter == b.letter;
}

using testing::frame;  // tests/support/can_frames.hpp
using testing::remote;

TEST(Slcan, ExactLines) {
  EXPECT_EQ(encode(frame(0x123, {0x11, 0x22})), "t12321122\r");
  EXPECT_EQ(encode(frame(0x000, {})), "t0000\r");
  EXPECT_EQ(encode(frame(0x001, {0xab})), "t0011AB\r");  // upper-case hex
  EXPECT_EQ(encode(frame(0x1ABCDEF0, {0xDE, 0xAD, 0xBE, 0xEF, 0x00, 0xFF, 0x07, 0x08}, true)),
            "T1ABCDEF08DEADBEEF00FF0708\r");
  EXPECT_EQ(encode(frame(0x5, {0x01}, true)), "T00000005101\r");
  EXPECT_EQ(encode(remote(0x7FF, 4)), "r7FF4\r");
  EXPECT_EQ(encode(remote(0x0, 0, true)), "R000000000\r");
  EXPECT_EQ(encode(remote(0x1FFFFFFF, 8, true)), "R1FFFFFFF8\r");
  // Remote frames carry no data, whatever the data bytes hold.
  fw::CanFrame r = remote(0x100, 2);
  r.data = {9, 9};
  EXPECT_EQ(encode(r), "r1002\r");
  std::array<char, fw::kSlcanMaxLine> out{};
  const std::size_t n = fw::encode_slcan(frame(0x123, {0x11, 0x22}), 0xEA5F, out);
  EXPECT_EQ(std::string(out.data(), n), "t12321122EA5F\r");
  EXPECT_EQ(encode(frame(0x1FFFFFFF, {1, 2, 3, 4, 5, 6, 7, 8}, true)).size(),
            fw::kSlcanMaxFrameLine);
}

TEST(Slcan, RefusesWhatItCannotWrite) {
  fw::CanFrame error;
  error.error = true;
  error.id = 0x40;
  EXPECT_EQ(encode(error), "");
  EXPECT_EQ(encode(frame(0x800, {})), "");  // an 11-bit id out of range
  EXPECT_EQ(encode(frame(0x20000000, {}, true)), "");
  fw::CanFrame nine = frame(0x1, {});
  nine.length = 9;
  EXPECT_EQ(encode(nine), "");
  // A buffer one short: nothing written; exactly long enough: the line.
  std::array<char, 10> out{};
  out.fill('#');
  const fw::CanFrame f = frame(0x123, {0x11, 0x22});  // 10 characters with the \r
  EXPECT_EQ(fw::encode_slcan(f, std::span<char>(out.data(), 9)), 0U);
  EXPECT_EQ(std::string(out.data(), out.size()), "##########");
  EXPECT_EQ(fw::encode_slcan(f, out), 10U);
  EXPECT_EQ(fw::encode_slcan(f, 0x1234, out), 0U);  // the time stamp needs 4 more
}

TEST(Slcan, RoundTripsEveryFormatAndDlcAtTheBoundaryIds) {
  int checked = 0;
  for (const bool extended : {false, true}) {
    const std::vector<std::uint32_t> ids =
        extended ? std::vector<std::uint32_t>{0, 0x7FF, 0x800, 0x12345678, 0x1FFFFFFF}
                 : std::vector<std::uint32_t>{0, 0x123, 0x7FF};
    for (const bool is_remote : {false, true}) {
      for (const std::uint32_t id : ids) {
        for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
          fw::CanFrame f;
          f.id = id;
          f.extended = extended;
          f.remote = is_remote;
          f.length = dlc;
          for (std::uint8_t k = 0; k < dlc && !is_remote; ++k) {
            f.data[k] = static_cast<std::uint8_t>(0xA5 ^ (k * 37 + id));
          }
          const std::string line = encode(f);
          ASSERT_EQ(line.size(), 1 + (extended ? 8U : 3U) + 1 + (is_remote ? 0U : 2U * dlc) + 1)
              << line;
          ASSERT_EQ(line.back(), '\r');
          EXPECT_EQ(line[0], is_remote ? (extended ? 'R' : 'r') : (extended ? 'T' : 't'));
          const fw::SlcanLine back = parse(std::string_view(line).substr(0, line.size() - 1));
          ASSERT_EQ(back.kind, SlcanKind::Frame) << line;
          EXPECT_EQ(back.frame, f) << line;
          EXPECT_FALSE(back.has_timestamp);
          // Through the decoder, and with a Z1 time stamp.
          fw::SlcanDecoder d;
          std::array<char, fw::kSlcanMaxLine> out{};
          const std::size_t n = fw::encode_slcan(f, 59999, out);
          const auto lines = decode_bytewise(d, line + std::string(out.data(), n));
          ASSERT_EQ(lines.size(), 2U);
          EXPECT_EQ(lines[0].frame, f);
          EXPECT_EQ(lines[1].frame, f);
          EXPECT_TRUE(lines[1].has_timestamp);
          EXPECT_EQ(lines[1].timestamp_ms, 59999);
          EXPECT_EQ(d.counters().frames, 2U);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 9 * (3 + 5));
}

TEST(Slcan, ReadsLowerCaseHexAndTimestamps) {
  const fw::SlcanLine a = parse("t1ab2ff0e");
  ASSERT_EQ(a.kind, SlcanKind::Frame);
  EXPECT_EQ(a.frame, frame(0x1AB, {0xFF, 0x0E}));
  const fw::SlcanLine b = parse("T1abcdef00c0ffe");  // DLC 0 and 5 digits: neither 0 nor 4
  ASSERT_EQ(b.kind, SlcanKind::Rejected);
  EXPECT_EQ(b.reason, SlcanReject::WrongLength);
  const fw::SlcanLine e = parse("T1abcdef01c0ffee");  // DLC 1: C0, then the time stamp FFEE
  ASSERT_EQ(e.kind, SlcanKind::Frame);
  EXPECT_EQ(e.frame, frame(0x1ABCDEF0, {0xC0}, true));
  EXPECT_EQ(e.timestamp_ms, 0xFFEE);
  const fw::SlcanLine c = parse("T1abcdef00c0fe");
  ASSERT_EQ(c.kind, SlcanKind::Frame);
  EXPECT_EQ(c.frame, frame(0x1ABCDEF0, {}, true));
  EXPECT_TRUE(c.has_timestamp);
  EXPECT_EQ(c.timestamp_ms, 0xC0FE);
  const fw::SlcanLine d = parse("r1234ABCD");  // remote, DLC 4, time stamp 0xABCD
  ASSERT_EQ(d.kind, SlcanKind::Frame);
  EXPECT_EQ(d.frame, remote(0x123, 4));
  EXPECT_EQ(d.timestamp_ms, 0xABCD);
}

struct Malformed {
  std::string content;
  SlcanReject reason;
};

TEST(Slcan, EveryRejectionReason) {
  const std::vector<Malformed> cases = {
      {"", SlcanReject::EmptyLine},
      {std::string(fw::kSlcanMaxLine, 'T'), SlcanReject::LineTooLong},
      {"x1230", SlcanReject::UnknownCommand},
      {"d1230", SlcanReject::UnknownCommand},  // CAN FD
      {"?", SlcanReject::UnknownCommand},
      {"t12G0", SlcanReject::BadHex},      // id
      {"t1231G0", SlcanReject::BadHex},    // data
      {"t123X", SlcanReject::BadHex},      // DLC
      {"t1230WXYZ", SlcanReject::BadHex},  // time stamp
      {"t 1230", SlcanReject::BadHex},
      {"s12G4", SlcanReject::BadHex},     // bit timing registers
      {"t12", SlcanReject::WrongLength},  // no DLC
      {"t", SlcanReject::WrongLength},
      {"T1234567", SlcanReject::WrongLength},
      {"t12321", SlcanReject::WrongLength},  // DLC 2, one digit
      {"t123211223", SlcanReject::WrongLength},
      {"t1232112233", SlcanReject::WrongLength},  // 6 digits: 2 bytes + 2, not + 4
      {"r1230FF", SlcanReject::WrongLength},      // a remote frame with data
      {"t1239001122334455667788", SlcanReject::DlcTooLarge},
      {"t123A", SlcanReject::DlcTooLarge},
      {"t8000", SlcanReject::IdOutOfRange},
      {"tFFF0", SlcanReject::IdOutOfRange},
      {"T200000000", SlcanReject::IdOutOfRange},
      {"RFFFFFFFF0", SlcanReject::IdOutOfRange},
      {"S9", SlcanReject::BadArgument},  // python-can's 83.3 k: not Lawicel's
      {"S", SlcanReject::BadArgument},
      {"Z2", SlcanReject::BadArgument},
      {"O1", SlcanReject::BadArgument},
      {"C ", SlcanReject::BadArgument},
      {"s12", SlcanReject::BadArgument},
      {"V12", SlcanReject::BadArgument},
      {"zz", SlcanReject::BadArgument},
  };
  fw::SlcanDecoder d;
  std::array<std::uint32_t, fw::kSlcanRejectCount> expected{};
  for (const auto& c : cases) {
    const auto lines = decode_bytewise(d, c.content + "\r");
    ASSERT_EQ(lines.size(), 1U) << c.content;
    EXPECT_EQ(lines[0].kind, SlcanKind::Rejected) << c.content;
    EXPECT_EQ(static_cast<int>(lines[0].reason), static_cast<int>(c.reason)) << c.content;
    const fw::SlcanLine direct = parse(c.content);
    EXPECT_EQ(direct.kind, SlcanKind::Rejected) << c.content;
    EXPECT_EQ(static_cast<int>(direct.reason), static_cast<int>(c.reason)) << c.content;
    ++expected[static_cast<std::size_t>(c.reason)];
  }
  for (std::size_t r = 0; r < fw::kSlcanRejectCount; ++r) {
    EXPECT_GE(expected[r], 1U) << "no case for reason " << r;
    EXPECT_EQ(d.counters().rejected[r], expected[r]) << "reason " << r;
  }
  EXPECT_EQ(d.counters().rejected_total(), cases.size());
  EXPECT_EQ(d.counters().frames, 0U);
  // The stable codes (counted by reason on the node).
  EXPECT_EQ(static_cast<int>(SlcanReject::EmptyLine), 0);
  EXPECT_EQ(static_cast<int>(SlcanReject::BadArgument), 7);
}

TEST(Slcan, LongestLinesAndOneMore) {
  const std::string longest = "T1FFFFFFF8" + std::string(16, 'F') + "EA5F";  // 30 + \r
  ASSERT_EQ(longest.size() + 1, fw::kSlcanMaxLine);
  fw::SlcanDecoder d;
  auto lines = decode_bytewise(d, longest + "\r" + longest + "0\r" + "t1230\r");
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].kind, SlcanKind::Frame);
  EXPECT_EQ(lines[0].timestamp_ms, 0xEA5F);
  EXPECT_EQ(lines[1].reason, SlcanReject::LineTooLong);
  EXPECT_EQ(lines[2].frame, frame(0x123, {}));
}

TEST(Slcan, ResynchronisesAfterGarbageAndOverLongLines) {
  fw::SlcanDecoder d;
  std::string stream = "garbage\r";
  stream += "junk without end" + std::string("t4561AA\r");  // the junk spoils one line only
  stream += std::string(500, 'x') + "\r";                   // far too long
  stream += std::string(200, '7');                          // too long, and then a frame...
  stream += "\rt1230\r";
  stream += std::string("\x00\xff\x13", 3) + "\r";
  stream += "T000000011FF\r";
  const auto lines = decode_bytewise(d, stream);
  ASSERT_EQ(lines.size(), 7U);
  EXPECT_EQ(lines[0].reason, SlcanReject::UnknownCommand);
  EXPECT_EQ(lines[1].reason, SlcanReject::UnknownCommand);
  EXPECT_EQ(lines[2].reason, SlcanReject::LineTooLong);
  EXPECT_EQ(lines[3].reason, SlcanReject::LineTooLong);
  ASSERT_EQ(lines[4].kind, SlcanKind::Frame);
  EXPECT_EQ(lines[4].frame, frame(0x123, {}));
  EXPECT_EQ(lines[5].reason, SlcanReject::UnknownCommand);
  ASSERT_EQ(lines[6].kind, SlcanKind::Frame);
  EXPECT_EQ(lines[6].frame, frame(0x1, {0xFF}, true));
  EXPECT_EQ(d.counters().frames, 2U);
  EXPECT_EQ(d.counters().rejected_count(SlcanReject::LineTooLong), 2U);
  EXPECT_EQ(d.counters().rejected_count(SlcanReject::UnknownCommand), 3U);
  // reset() drops a partial line.
  EXPECT_FALSE(d.feed('t'));
  EXPECT_FALSE(d.feed('1'));
  d.reset();
  const auto after = decode_bytewise(d, "t7FF0\r");
  ASSERT_EQ(after.size(), 1U);
  EXPECT_EQ(after[0].frame, frame(0x7FF, {}));
}

TEST(Slcan, CrLfBellAndAcks) {
  fw::SlcanDecoder d;
  const auto lines = decode_bytewise(d, "t1230\r\nt4561AA\r\n\a\rz\rZ\rt7FF0\a");
  ASSERT_EQ(lines.size(), 7U);
  EXPECT_EQ(lines[0].frame, frame(0x123, {}));
  EXPECT_EQ(lines[1].frame, frame(0x456, {0xAA}));
  EXPECT_EQ(lines[2].kind, SlcanKind::Bell);
  EXPECT_EQ(lines[3].reason, SlcanReject::EmptyLine);  // a device's ack
  EXPECT_EQ(lines[4].kind, SlcanKind::Reply);
  EXPECT_EQ(lines[4].letter, 'z');
  EXPECT_EQ(lines[5].kind, SlcanKind::Reply);
  EXPECT_EQ(lines[5].letter, 'Z');
  EXPECT_EQ(lines[6].frame, frame(0x7FF, {}));  // BEL ends a line, as in the kernel's driver
  EXPECT_EQ(d.counters().bells, 1U);
  EXPECT_EQ(d.counters().replies, 2U);
  EXPECT_EQ(d.counters().rejected_total(), 1U);
  // A \n inside a line is not skipped.
  EXPECT_EQ(decode_bytewise(d, "t12\n30\r")[0].reason, SlcanReject::BadHex);
}

TEST(Slcan, Commands) {
  struct Case {
    std::string content;
    fw::SlcanCommand command;
    std::uint32_t argument;
  };
  const std::vector<Case> cases = {
      {"O", fw::SlcanCommand::Open, 0},
      {"C", fw::SlcanCommand::Close, 0},
      {"L", fw::SlcanCommand::ListenOnly, 0},
      {"S0", fw::SlcanCommand::Bitrate, 0},
      {"S6", fw::SlcanCommand::Bitrate, 6},
      {"S8", fw::SlcanCommand::Bitrate, 8},
      {"s031C", fw::SlcanCommand::BitTiming, 0x031C},
      {"s00b8c5", fw::SlcanCommand::BitTiming, 0x00B8C5},
      {"V", fw::SlcanCommand::Version, 0},
      {"v", fw::SlcanCommand::FirmwareVersion, 0},
      {"N", fw::SlcanCommand::SerialNumber, 0},
      {"Z0", fw::SlcanCommand::Timestamps, 0},
      {"Z1", fw::SlcanCommand::Timestamps, 1},
      {"F", fw::SlcanCommand::StatusFlags, 0},
  };
  fw::SlcanDecoder d;
  for (const auto& c : cases) {
    const auto lines = decode_bytewise(d, c.content + "\r");
    ASSERT_EQ(lines.size(), 1U);
    EXPECT_EQ(lines[0].kind, SlcanKind::Command) << c.content;
    EXPECT_EQ(lines[0].command, c.command) << c.content;
    EXPECT_EQ(lines[0].argument, c.argument) << c.content;
    EXPECT_EQ(lines[0].letter, c.content[0]);
  }
  EXPECT_EQ(d.counters().commands, cases.size());
  // What the kernel's driver and slcand send to open a channel at 1 Mbit/s, in one write.
  const auto open = decode_bytewise(d, "C\rS8\rF\rO\r");
  ASSERT_EQ(open.size(), 4U);
  EXPECT_EQ(open[0].command, fw::SlcanCommand::Close);
  EXPECT_EQ(open[1].command, fw::SlcanCommand::Bitrate);
  EXPECT_EQ(open[2].command, fw::SlcanCommand::StatusFlags);
  EXPECT_EQ(open[3].command, fw::SlcanCommand::Open);
  // The replies a device sends back for queries.
  for (const std::string reply : {"V1013", "v0102", "NA1b2", "F00", "z", "Z"}) {
    EXPECT_EQ(parse(reply).kind, SlcanKind::Reply) << reply;
    EXPECT_EQ(parse(reply).letter, reply[0]);
  }
}

TEST(Slcan, ByteWiseAndBufferWiseFeedingAgree) {
  std::string stream;
  std::mt19937 random(7);
  const std::vector<std::string> pieces = {"t12321122\r",
                                           "T1ABCDEF08DEADBEEF00FF0708\r",
                                           "r7FF4\r",
                                           "R000000000\r",
                                           "\r",
                                           "\a",
                                           "z\r",
                                           "S8\r",
                                           "O\r",
                                           "garbage\r",
                                           std::string(90, 'q') + "\r",
                                           "t1230EA5F\r\n",
                                           "t12\r",
                                           "T200000000\r",
                                           "\n",
                                           "V1013\r",
                                           "tFFF0\r"};
  for (int k = 0; k < 400; ++k) {
    stream += pieces[random() % pieces.size()];
    if (random() % 17 == 0) {
      stream += static_cast<char>(random() % 256);  // a stray byte spoils one line
    }
  }
  fw::SlcanDecoder bytewise;
  const auto expected = decode_bytewise(bytewise, stream);
  ASSERT_GT(expected.size(), 300U);
  for (const std::size_t chunk :
       {std::size_t{1}, std::size_t{3}, std::size_t{31}, std::size_t{64}, stream.size()}) {
    fw::SlcanDecoder spans;
    const auto got = decode_spans(spans, stream, chunk);
    ASSERT_EQ(got.size(), expected.size()) << "chunk " << chunk;
    for (std::size_t k = 0; k < got.size(); ++k) {
      ASSERT_TRUE(same(got[k], expected[k])) << "chunk " << chunk << ", line " << k;
    }
    EXPECT_EQ(spans.counters().frames, bytewise.counters().frames);
    EXPECT_EQ(spans.counters().rejected, bytewise.counters().rejected);
  }
}

std::string reply(const fw::SlcanLine& line, bool ok, const fw::SlcanIdentity& id = {}) {
  std::array<char, 16> out{};
  return {out.data(), fw::encode_slcan_reply(line, ok, id, out)};
}

TEST(Slcan, NodeReplies) {
  fw::SlcanIdentity id;
  id.hardware_version = 1;
  id.software_version = 2;
  id.serial_number = 0xBEEF;
  id.status_flags = 0x0A;
  EXPECT_EQ(reply(parse("O"), true), "\r");
  EXPECT_EQ(reply(parse("S8"), true), "\r");
  EXPECT_EQ(reply(parse("O"), false), "\a");
  EXPECT_EQ(reply(parse("V"), true, id), "V0102\r");  // python-can reads int(V[1:3]), int(V[3:5])
  EXPECT_EQ(reply(parse("v"), true, id), "v0102\r");
  EXPECT_EQ(reply(parse("N"), true, id), "NBEEF\r");
  EXPECT_EQ(reply(parse("F"), true, id), "F0A\r");
  EXPECT_EQ(reply(parse("t1230"), true), "z\r");
  EXPECT_EQ(reply(parse("T000000010"), true), "Z\r");
  EXPECT_EQ(reply(parse("r1230"), true), "z\r");
  EXPECT_EQ(reply(parse("t1230"), false), "\a");
  EXPECT_EQ(reply(parse("t12"), true), "\a");  // a malformed line
  EXPECT_EQ(reply(parse("S9"), true), "\a");
  EXPECT_EQ(reply(parse(""), true), "");   // an empty line: no answer
  EXPECT_EQ(reply(parse("z"), true), "");  // nor to a reply
  fw::SlcanLine bell;
  bell.kind = SlcanKind::Bell;
  EXPECT_EQ(reply(bell, true), "");
  std::array<char, 3> small{};
  EXPECT_EQ(fw::encode_slcan_reply(parse("V"), true, id, small), 0U);
  EXPECT_EQ(fw::encode_slcan_reply(parse("O"), true, id, small), 1U);
  // A node's reply to a V is a reply, not a command, to the decoder on the other side.
  EXPECT_EQ(parse("V0102").kind, SlcanKind::Reply);
}

}  // namespace
}  // namespace slimo
