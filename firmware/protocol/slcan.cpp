#include "firmware/protocol/slcan.hpp"

namespace slimo::firmware::protocol {

namespace {

constexpr std::array<char, 16> kHexDigits = {'0', '1', '2', '3', '4', '5', '6', '7',
                                             '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::size_t kTimestampDigits = 4;

// The value of a hex digit, -1 for any other character.
int hex_value(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  return -1;
}

bool is_decimal(char c) {
  return c >= '0' && c <= '9';
}

bool is_alphanumeric(char c) {
  return is_decimal(c) || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}

// The digits of s (at most 8) as a hex number; false when one is not a hex digit.
bool parse_hex(std::span<const char> s, std::uint32_t& value) {
  std::uint32_t v = 0;
  for (const char c : s) {
    const int d = hex_value(c);
    if (d < 0) {
      return false;
    }
    v = (v << 4U) | static_cast<std::uint32_t>(d);
  }
  value = v;
  return true;
}

// Writes `digits` upper-case hex digits of v at out[at..]; returns the position after them.
std::size_t put_hex(std::uint32_t v, std::size_t digits, std::span<char> out, std::size_t at) {
  for (std::size_t k = 0; k < digits; ++k) {
    out[at + digits - 1 - k] = kHexDigits[(v >> (4U * k)) & 0xFU];
  }
  return at + digits;
}

std::size_t put_decimal2(std::uint8_t v, std::span<char> out, std::size_t at) {
  const auto two = static_cast<std::uint8_t>(v % 100U);
  out[at] = static_cast<char>('0' + two / 10U);
  out[at + 1] = static_cast<char>('0' + two % 10U);
  return at + 2;
}

SlcanLine rejected(SlcanReject reason) {
  SlcanLine line;
  line.kind = SlcanKind::Rejected;
  line.reason = reason;
  return line;
}

SlcanLine command(SlcanCommand c, char letter, std::uint32_t argument = 0) {
  SlcanLine line;
  line.kind = SlcanKind::Command;
  line.command = c;
  line.letter = letter;
  line.argument = argument;
  return line;
}

SlcanLine reply(char letter) {
  SlcanLine line;
  line.kind = SlcanKind::Reply;
  line.letter = letter;
  return line;
}

// t, T, r, R: the id, the DLC, the data unless remote, and an optional time stamp.
SlcanLine parse_frame(std::span<const char> s) {
  const char type = s[0];
  const bool extended = type == 'T' || type == 'R';
  const bool remote = type == 'r' || type == 'R';
  const std::size_t id_digits = extended ? kExtendedIdDigits : kStandardIdDigits;
  const std::size_t header = 1 + id_digits + 1;  // type, id, DLC
  if (s.size() < header) {
    return rejected(SlcanReject::WrongLength);
  }
  std::uint32_t id = 0;
  if (!parse_hex(s.subspan(1, id_digits), id)) {
    return rejected(SlcanReject::BadHex);
  }
  if (id > (extended ? kExtendedIdMask : kStandardIdMask)) {
    return rejected(SlcanReject::IdOutOfRange);
  }
  const char dlc = s[header - 1];
  if (!is_decimal(dlc)) {
    return rejected(hex_value(dlc) < 0 ? SlcanReject::BadHex : SlcanReject::DlcTooLarge);
  }
  const auto length = static_cast<std::uint8_t>(dlc - '0');
  if (length > kMaxDataLength) {
    return rejected(SlcanReject::DlcTooLarge);
  }
  const std::size_t payload = remote ? 0U : 2U * length;
  const std::size_t rest = s.size() - header;
  if (rest != payload && rest != payload + kTimestampDigits) {
    return rejected(SlcanReject::WrongLength);
  }
  SlcanLine line;
  line.kind = SlcanKind::Frame;
  line.frame.id = id;
  line.frame.length = length;
  line.frame.extended = extended;
  line.frame.remote = remote;
  for (std::size_t k = 0; k < payload / 2; ++k) {
    std::uint32_t byte = 0;
    if (!parse_hex(s.subspan(header + 2 * k, 2), byte)) {
      return rejected(SlcanReject::BadHex);
    }
    line.frame.data[k] = static_cast<std::uint8_t>(byte);
  }
  if (rest != payload) {
    std::uint32_t t = 0;
    if (!parse_hex(s.subspan(header + payload, kTimestampDigits), t)) {
      return rejected(SlcanReject::BadHex);
    }
    line.has_timestamp = true;
    line.timestamp_ms = static_cast<std::uint16_t>(t);
  }
  return line;
}

// A command, or a device's reply that begins with the same letter.
SlcanLine parse_command(std::span<const char> s) {
  const char letter = s[0];
  const std::size_t n = s.size();
  auto all = [&](bool (*test)(char)) {
    for (std::size_t k = 1; k < n; ++k) {
      if (!test(s[k])) {
        return false;
      }
    }
    return true;
  };
  switch (letter) {
    case 'O':
      return n == 1 ? command(SlcanCommand::Open, letter) : rejected(SlcanReject::BadArgument);
    case 'C':
      return n == 1 ? command(SlcanCommand::Close, letter) : rejected(SlcanReject::BadArgument);
    case 'L':
      return n == 1 ? command(SlcanCommand::ListenOnly, letter)
                    : rejected(SlcanReject::BadArgument);
    case 'S':
      if (n == 2 && s[1] >= '0' && s[1] <= '8') {
        return command(SlcanCommand::Bitrate, letter, static_cast<std::uint32_t>(s[1] - '0'));
      }
      return rejected(SlcanReject::BadArgument);
    case 's': {
      if (n != 5 && n != 7) {  // BTR0 BTR1 (SJA1000), or three registers (MCP2515)
        return rejected(SlcanReject::BadArgument);
      }
      std::uint32_t registers = 0;
      if (!parse_hex(s.subspan(1), registers)) {
        return rejected(SlcanReject::BadHex);
      }
      return command(SlcanCommand::BitTiming, letter, registers);
    }
    case 'Z':
      if (n == 1) {
        return reply(letter);  // an extended frame was sent
      }
      if (n == 2 && (s[1] == '0' || s[1] == '1')) {
        return command(SlcanCommand::Timestamps, letter, static_cast<std::uint32_t>(s[1] - '0'));
      }
      return rejected(SlcanReject::BadArgument);
    case 'z':
      return n == 1 ? reply(letter) : rejected(SlcanReject::BadArgument);
    case 'V':
    case 'v':
      if (n == 1) {
        return command(letter == 'V' ? SlcanCommand::Version : SlcanCommand::FirmwareVersion,
                       letter);
      }
      return n == 5 && all(is_decimal) ? reply(letter) : rejected(SlcanReject::BadArgument);
    case 'N':
      if (n == 1) {
        return command(SlcanCommand::SerialNumber, letter);
      }
      return n == 5 && all(is_alphanumeric) ? reply(letter) : rejected(SlcanReject::BadArgument);
    case 'F':
      if (n == 1) {
        return command(SlcanCommand::StatusFlags, letter);
      }
      return n == 3 && all([](char c) { return hex_value(c) >= 0; })
                 ? reply(letter)
                 : rejected(SlcanReject::BadArgument);
    default:
      return rejected(SlcanReject::UnknownCommand);
  }
}

std::size_t encode_line(const CanFrame& f, const std::uint16_t* timestamp_ms, std::span<char> out) {
  if (f.error || !well_formed(f)) {
    return 0;
  }
  const std::size_t id_digits = f.extended ? kExtendedIdDigits : kStandardIdDigits;
  const std::size_t payload = f.remote ? 0U : 2U * f.length;
  const std::size_t size =
      1 + id_digits + 1 + payload + (timestamp_ms != nullptr ? kTimestampDigits : 0U) + 1;
  if (out.size() < size) {
    return 0;
  }
  out[0] = f.remote ? (f.extended ? 'R' : 'r') : (f.extended ? 'T' : 't');
  std::size_t at = put_hex(f.id, id_digits, out, 1);
  out[at++] = static_cast<char>('0' + f.length);
  for (std::size_t k = 0; k < payload / 2; ++k) {
    at = put_hex(f.data[k], 2, out, at);
  }
  if (timestamp_ms != nullptr) {
    at = put_hex(*timestamp_ms, kTimestampDigits, out, at);
  }
  out[at++] = '\r';
  return at;
}

}  // namespace

std::size_t encode_slcan(const CanFrame& f, std::span<char> out) {
  return encode_line(f, nullptr, out);
}

std::size_t encode_slcan(const CanFrame& f, std::uint16_t timestamp_ms, std::span<char> out) {
  return encode_line(f, &timestamp_ms, out);
}

SlcanLine parse_slcan_line(std::span<const char> content) {
  if (content.empty()) {
    return rejected(SlcanReject::EmptyLine);
  }
  if (content.size() >= kSlcanMaxLine) {
    return rejected(SlcanReject::LineTooLong);
  }
  switch (content[0]) {
    case 't':
    case 'T':
    case 'r':
    case 'R':
      return parse_frame(content);
    default:
      return parse_command(content);
  }
}

std::uint32_t SlcanCounters::rejected_total() const {
  std::uint32_t n = 0;
  for (const std::uint32_t r : rejected) {
    n += r;
  }
  return n;
}

SlcanLine SlcanDecoder::count(const SlcanLine& line) {
  switch (line.kind) {
    case SlcanKind::Frame:
      ++counters_.frames;
      break;
    case SlcanKind::Command:
      ++counters_.commands;
      break;
    case SlcanKind::Reply:
      ++counters_.replies;
      break;
    case SlcanKind::Bell:
      ++counters_.bells;
      break;
    case SlcanKind::Rejected:
      ++counters_.rejected[static_cast<std::size_t>(line.reason)];
      break;
  }
  return line;
}

std::optional<SlcanLine> SlcanDecoder::feed(char byte) {
  if (byte == '\r' || byte == kSlcanNack) {
    const bool overflow = overflow_;
    const std::size_t length = length_;
    length_ = 0;
    overflow_ = false;
    if (overflow) {
      return count(rejected(SlcanReject::LineTooLong));
    }
    if (length == 0 && byte == kSlcanNack) {
      SlcanLine bell;
      bell.kind = SlcanKind::Bell;
      return count(bell);
    }
    return count(parse_slcan_line(std::span<const char>(buffer_.data(), length)));
  }
  if (overflow_ || (byte == '\n' && length_ == 0)) {
    return std::nullopt;  // skipping an over-long line, or the \n of a \r\n
  }
  if (length_ == buffer_.size()) {
    overflow_ = true;
    return std::nullopt;
  }
  buffer_[length_++] = byte;
  return std::nullopt;
}

std::size_t SlcanDecoder::feed(std::span<const char> bytes, std::optional<SlcanLine>& line) {
  line.reset();
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    line = feed(bytes[k]);
    if (line) {
      return k + 1;
    }
  }
  return bytes.size();
}

void SlcanDecoder::reset() {
  length_ = 0;
  overflow_ = false;
}

std::size_t encode_slcan_reply(const SlcanLine& line, bool ok, const SlcanIdentity& identity,
                               std::span<char> out) {
  std::array<char, 8> reply{};
  std::size_t n = 0;
  switch (line.kind) {
    case SlcanKind::Reply:
    case SlcanKind::Bell:
      return 0;
    case SlcanKind::Rejected:
      if (line.reason == SlcanReject::EmptyLine) {
        return 0;
      }
      reply[n++] = kSlcanNack;
      break;
    case SlcanKind::Frame:
      if (ok) {
        reply[n++] = line.frame.extended ? 'Z' : 'z';
        reply[n++] = kSlcanAck;
      } else {
        reply[n++] = kSlcanNack;
      }
      break;
    case SlcanKind::Command:
      if (!ok) {
        reply[n++] = kSlcanNack;
        break;
      }
      switch (line.command) {
        case SlcanCommand::Version:
        case SlcanCommand::FirmwareVersion:
          reply[n++] = line.letter == 'v' ? 'v' : 'V';
          n = put_decimal2(identity.hardware_version, reply, n);
          n = put_decimal2(identity.software_version, reply, n);
          break;
        case SlcanCommand::SerialNumber:
          reply[n++] = 'N';
          n = put_hex(identity.serial_number, 4, reply, n);
          break;
        case SlcanCommand::StatusFlags:
          reply[n++] = 'F';
          n = put_hex(identity.status_flags, 2, reply, n);
          break;
        default:
          break;
      }
      reply[n++] = kSlcanAck;
      break;
  }
  if (out.size() < n) {
    return 0;
  }
  for (std::size_t k = 0; k < n; ++k) {
    out[k] = reply[k];
  }
  return n;
}

}  // namespace slimo::firmware::protocol
