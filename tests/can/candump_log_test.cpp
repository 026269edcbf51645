// The candump log writer and reader: round trips, the exact lines of candump and python-can,
// every rejection with its reason and line, and garbled input.
#include "can/candump_log.hpp"

#include <algorithm>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/can/sample_frames.hpp"

namespace slimo::can {
namespace {

using testing::error_frame;
using testing::every_kind;
using testing::frame;
using testing::remote;

std::string write_log(const std::vector<LoggedFrame>& frames) {
  std::ostringstream out;
  CandumpWriter writer(out);
  for (const auto& f : frames) {
    writer.write(f);
  }
  return out.str();
}

std::vector<LoggedFrame> read_all(CandumpReader& reader) {
  std::vector<LoggedFrame> frames;
  while (auto f = reader.next()) {
    frames.push_back(*f);
  }
  return frames;
}

std::vector<LoggedFrame> read_log(const std::string& text) {
  std::istringstream in(text);
  CandumpReader reader(in, "test.log");
  return read_all(reader);
}

LoggedFrame parsed_frame(std::string_view line) {
  auto parsed = parse_candump_line(line);
  if (const auto* e = std::get_if<LineError>(&parsed)) {
    ADD_FAILURE() << line << ": " << describe(e->reason) << ": " << e->detail;
  }
  const auto* f = std::get_if<LoggedFrame>(&parsed);
  return f != nullptr ? *f : LoggedFrame{};
}

TEST(CandumpLog, EveryFrameKindRoundTripsExactly) {
  auto frames = every_kind();
  frames.push_back({0, "vcan0", frame(0x001, {0x01}), 0});
  frames.push_back({std::numeric_limits<std::int64_t>::max(), "x", frame(0x002, {}), 'T'});
  EXPECT_EQ(read_log(write_log(frames)), frames);
}

TEST(CandumpLog, RandomFramesRoundTripExactly) {
  std::mt19937_64 rng(6);
  std::vector<LoggedFrame> frames;
  for (int i = 0; i < 2000; ++i) {
    LoggedFrame f{static_cast<std::int64_t>(rng() >> 1), "can" + std::to_string(i % 3), {}, 0};
    const auto kind = rng() % 4;
    f.frame.remote = kind == 2;
    f.frame.error = kind == 3;
    f.frame.extended = kind == 1 || (f.frame.remote && rng() % 2 == 0);
    f.frame.id = static_cast<std::uint32_t>(rng()) &
                 (f.frame.extended || f.frame.error ? 0x1FFFFFFFU : 0x7FFU);
    f.frame.length = static_cast<std::uint8_t>(rng() % 9);
    for (std::size_t k = 0; k < f.frame.length && !f.frame.remote; ++k) {
      f.frame.data[k] = static_cast<std::uint8_t>(rng());
    }
    f.direction = "\0RT"[rng() % 3];
    frames.push_back(f);
  }
  EXPECT_EQ(read_log(write_log(frames)), frames);
}

TEST(CandumpLog, WritesTheLinesCandumpWrites) {
  EXPECT_EQ(
      format_candump_line({1436509052249713, "vcan0", frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})}),
      "(1436509052.249713) vcan0 123#DEADBEEF");
  EXPECT_EQ(format_candump_line({1, "can1", frame(0x12345678, {0x01, 0x02}, true), 'T'}),
            "(0000000000.000001) can1 12345678#0102 T");
  EXPECT_EQ(format_candump_line({2'000'000, "can0", frame(0x5, {}, true), 'R'}),
            "(0000000002.000000) can0 00000005# R");
  EXPECT_EQ(format_candump_line({0, "can0", remote(0x7FF, 5)}), "(0000000000.000000) can0 7FF#R5");
  EXPECT_EQ(format_candump_line({0, "can0", remote(0x00A, 0)}), "(0000000000.000000) can0 00A#R");
  EXPECT_EQ(format_candump_line({0, "can0", error_frame(0x80, {0, 0, 0, 0, 0, 0, 0, 0})}),
            "(0000000000.000000) can0 20000080#0000000000000000");
}

TEST(CandumpLog, RefusesToWriteWhatTheFormatCannotHold) {
  CanFrame extended_error = error_frame(0x80, {});
  extended_error.extended = true;
  CanFrame remote_error = error_frame(0x80, {});
  remote_error.remote = true;
  CanFrame nine_bytes = frame(0x1, {});
  nine_bytes.length = 9;
  const std::vector<LoggedFrame> bad{
      {-1, "can0", frame(0x1, {}), 0},
      {0, "", frame(0x1, {}), 0},
      {0, "can 0", frame(0x1, {}), 0},
      {0, "can0", frame(0x800, {}), 0},
      {0, "can0", frame(0x20000000, {}, true), 0},
      {0, "can0", nine_bytes, 0},
      {0, "can0", extended_error, 0},
      {0, "can0", remote_error, 0},
      {0, "can0", frame(0x1, {}), 'r'},
  };
  for (const auto& f : bad) {
    EXPECT_THROW((void)format_candump_line(f), std::invalid_argument) << f.frame.id;
  }
}

TEST(CandumpLog, ReadsCandumpLines) {
  // candump -L; -x appends the direction; with interfaces of different name lengths candump
  // right-aligns them.
  EXPECT_EQ(parsed_frame("(1436509052.249713) vcan0 123#DEADBEEF"),
            (LoggedFrame{1436509052249713, "vcan0", frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})}));
  EXPECT_EQ(parsed_frame("(1436509052.249713)  can0 12345678#R T"),
            (LoggedFrame{1436509052249713, "can0", remote(0x12345678, 0, true), 'T'}));
  EXPECT_EQ(parsed_frame("(0000000001.000000) can0 7FF#R5"),
            (LoggedFrame{1'000'000, "can0", remote(0x7FF, 5)}));
  EXPECT_EQ(parsed_frame("(0000000001.000000) can0 20000004#0004000000000000"),
            (LoggedFrame{1'000'000, "can0", error_frame(0x4, {0, 4, 0, 0, 0, 0, 0, 0})}));
}

TEST(CandumpLog, ReadsPythonCanWriterLines) {
  // CanutilsLogWriter (python-can 4.1): "(%f)", a direction on every non-error line, RTR
  // without a length, error frames as 20000080# with the message's data and no direction.
  EXPECT_EQ(parsed_frame("(1.500000) vcan0 123#DEADBEEF R"),
            (LoggedFrame{1'500'000, "vcan0", frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), 'R'}));
  EXPECT_EQ(parsed_frame("(0.000001) can2 00000042#R T"),
            (LoggedFrame{1, "can2", remote(0x42, 0, true), 'T'}));
  EXPECT_EQ(parsed_frame("(1436509052.249713) vcan0 20000080#"),
            (LoggedFrame{1436509052249713, "vcan0", error_frame(0x80, {})}));
}

TEST(CandumpLog, AcceptsLowercaseHexCarriageReturnsAndBlankLines) {
  EXPECT_EQ(parsed_frame("(1.000000) vcan0 1ab#deadbeef t\r"),
            (LoggedFrame{1'000'000, "vcan0", frame(0x1AB, {0xDE, 0xAD, 0xBE, 0xEF}), 'T'}));
  EXPECT_EQ(parsed_frame("(1.000000)\tvcan0\t1ab#r3 r"),
            (LoggedFrame{1'000'000, "vcan0", remote(0x1AB, 3), 'R'}));
  EXPECT_EQ(read_log("\n   \n(1.000000) vcan0 001#\n\t\r\n").size(), 1u);
}

struct BadLine {
  std::string line;
  Rejection reason;
};

const std::vector<BadLine>& bad_lines() {
  static const std::vector<BadLine> lines{
      {"1.000000 vcan0 123#", Rejection::bad_timestamp},
      {"# a comment", Rejection::bad_timestamp},  // candump writes none; python-can reads none
      {"(1.5) vcan0 123#", Rejection::bad_timestamp},
      {"(1.0000001) vcan0 123#", Rejection::bad_timestamp},
      {"(1,000000) vcan0 123#", Rejection::bad_timestamp},
      {"(.000000) vcan0 123#", Rejection::bad_timestamp},
      {"(1.00000a) vcan0 123#", Rejection::bad_timestamp},
      {"(-1.000000) vcan0 123#", Rejection::bad_timestamp},
      {"(+1.000000) vcan0 123#", Rejection::bad_timestamp},
      {"(1.-00001) vcan0 123#", Rejection::bad_timestamp},
      {"(99999999999999999999.000000) vcan0 123#", Rejection::bad_timestamp},
      {"(9223372036855.000000) vcan0 123#", Rejection::bad_timestamp},  // > int64 µs
      {"(9223372036854.775808) vcan0 123#", Rejection::bad_timestamp},
      {"(1.000000 vcan0 123#", Rejection::bad_timestamp},
      {"(1.000000)", Rejection::missing_field},
      {"(1.000000) vcan0", Rejection::missing_field},
      {"(1.000000) vcan0 12#11", Rejection::bad_id},
      {"(1.000000) vcan0 1234#11", Rejection::bad_id},
      {"(1.000000) vcan0 123456789#11", Rejection::bad_id},
      {"(1.000000) vcan0 12G#11", Rejection::bad_id},
      {"(1.000000) vcan0 +12#11", Rejection::bad_id},
      {"(1.000000) vcan0 #11", Rejection::bad_id},
      {"(1.000000) vcan0 123", Rejection::bad_id},
      {"(1.000000) vcan0 800#", Rejection::id_out_of_range},
      {"(1.000000) vcan0 FFF#", Rejection::id_out_of_range},
      {"(1.000000) vcan0 40000000#", Rejection::id_out_of_range},  // CAN_RTR_FLAG
      {"(1.000000) vcan0 80000123#", Rejection::id_out_of_range},  // CAN_EFF_FLAG
      {"(1.000000) vcan0 123#1", Rejection::bad_data},
      {"(1.000000) vcan0 123#GG", Rejection::bad_data},
      {"(1.000000) vcan0 123#DE.AD", Rejection::bad_data},
      {"(1.000000) vcan0 123#R9", Rejection::bad_data},
      {"(1.000000) vcan0 123#R10", Rejection::bad_data},
      {"(1.000000) vcan0 123#RX", Rejection::bad_data},
      {"(1.000000) vcan0 20000080#R", Rejection::bad_data},
      {"(1.000000) vcan0 123#000102030405060708", Rejection::too_long},
      {"(1.000000) vcan0 123##1DEADBEEF", Rejection::fd_unsupported},
      {"(1.000000) vcan0 12345678##0", Rejection::fd_unsupported},
      {"(1.000000) vcan0 123#11 X", Rejection::trailing_garbage},
      {"(1.000000) vcan0 123#11 RT", Rejection::trailing_garbage},
      {"(1.000000) vcan0 123#11 R T", Rejection::trailing_garbage},
  };
  return lines;
}

TEST(CandumpLog, RejectsEveryMalformedLineWithItsReason) {
  for (const auto& [line, reason] : bad_lines()) {
    const auto parsed = parse_candump_line(line);
    const auto* e = std::get_if<LineError>(&parsed);
    ASSERT_NE(e, nullptr) << line;
    EXPECT_EQ(e->reason, reason) << line << ": " << describe(e->reason) << ": " << e->detail;
  }
}

TEST(CandumpLog, StrictReaderNamesFileLineAndReason) {
  for (const auto& [line, reason] : bad_lines()) {
    std::istringstream in("(1.000000) vcan0 123#\n\n" + line + "\n(2.000000) vcan0 123#\n");
    CandumpReader reader(in, "bus.log");
    ASSERT_TRUE(reader.next().has_value());
    try {
      (void)reader.next();
      ADD_FAILURE() << "accepted " << line;
    } catch (const CandumpError& e) {
      EXPECT_EQ(e.line(), 3u);
      EXPECT_EQ(e.reason(), reason);
      EXPECT_EQ(
          std::string(e.what()).rfind("bus.log:3: " + std::string(describe(reason)) + ": ", 0), 0u)
          << e.what();
    }
  }
}

TEST(CandumpLog, LenientReaderCountsRejectionsByReasonAndKeepsGoodLines) {
  std::string text;
  Rejections expected;
  for (const auto& [line, reason] : bad_lines()) {
    text += "(1.000000) vcan0 123#\n" + line + "\n";
    expected.add(reason);
  }
  std::istringstream in(text);
  CandumpReader reader(in, "bus.log", Strictness::lenient);
  EXPECT_EQ(read_all(reader).size(), bad_lines().size());
  EXPECT_EQ(reader.rejections().counts, expected.counts);
  EXPECT_EQ(reader.rejections().total(), bad_lines().size());
  EXPECT_EQ(reader.lines_read(), 2 * bad_lines().size());
}

TEST(CandumpLog, AMissingFileIsAnErrorNamingIt) {
  try {
    (void)read_candump_file("/nonexistent/bus.log");
    ADD_FAILURE() << "read a missing file";
  } catch (const CandumpError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/bus.log: cannot read");
    EXPECT_EQ(e.line(), 0u);
    EXPECT_FALSE(e.reason().has_value());
  }
}

// Valid lines with random edits (a byte inserted, lost, changed, a run repeated) and random
// bytes: nothing crashes, every line is a frame, a blank or a counted rejection, and every
// frame read is well formed and survives a rewrite.
TEST(CandumpLog, GarbledLinesNeverCrashAndAreCounted) {
  std::mt19937 rng(862);
  const std::string alphabet = "()#.RrTt 0123456789ABCDEFabcdefG-+\t\r\x01\x7F\x80\xFF";
  const auto random_char = [&] {
    return rng() % 4 == 0 ? static_cast<char>(rng() % 255 + 1)  // any byte but NUL
                          : alphabet[rng() % alphabet.size()];
  };
  const auto samples = every_kind();
  std::vector<std::string> lines;
  for (int i = 0; i < 20000; ++i) {
    std::string line = format_candump_line(samples[rng() % samples.size()]);
    for (auto edits = rng() % 4; edits > 0; --edits) {
      const std::size_t at = rng() % (line.size() + 1);
      switch (rng() % 4) {
        case 0:
          line.insert(at, 1, random_char());
          break;
        case 1:
          line.erase(at, 1);
          break;
        case 2:
          line.insert(at, line.substr(at, rng() % 8));
          break;  // repeated bytes
        default:
          line.replace(at, 1, 1, random_char());
          break;
      }
    }
    if (i % 10 == 0) {
      line.assign(rng() % 80, ' ');
      std::ranges::generate(line, random_char);
    }
    std::ranges::replace(line, '\n', ' ');
    lines.push_back(line);
  }
  std::string text;
  std::size_t frames = 0;
  std::size_t blanks = 0;
  for (const auto& line : lines) {
    text += line + "\n";
    auto parsed = parse_candump_line(line);
    blanks += std::holds_alternative<std::monostate>(parsed) ? 1 : 0;
    if (const auto* f = std::get_if<LoggedFrame>(&parsed)) {
      ++frames;
      ASSERT_TRUE(well_formed(f->frame)) << line;
      EXPECT_EQ(parsed_frame(format_candump_line(*f)), *f) << line;
    }
  }
  std::istringstream in(text);
  CandumpReader reader(in, "garbled.log", Strictness::lenient);
  EXPECT_EQ(read_all(reader).size(), frames);
  EXPECT_EQ(reader.rejections().total(), lines.size() - frames - blanks);
  EXPECT_GT(frames, 1000u);
  EXPECT_GT(reader.rejections().total(), 5000u);
  for (std::size_t r = 0; r < kRejectionKinds; ++r) {
    EXPECT_GT(reader.rejections().counts[r], 0u) << describe(static_cast<Rejection>(r));
  }
}

}  // namespace
}  // namespace slimo::can
