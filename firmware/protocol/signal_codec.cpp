#include "firmware/protocol/signal_codec.hpp"

#include <cmath>

namespace slimo::firmware::protocol {

namespace {

std::uint64_t mask_of(std::uint8_t bits) {
  return bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1U;
}

bool in_range(const SignalDefinition& s, std::int64_t raw) {
  return raw >= s.raw_min && raw <= s.raw_max;
}

std::uint64_t with_field(std::uint64_t word, std::uint8_t start, std::uint8_t bits,
                         std::int64_t raw) {
  const std::uint64_t mask = mask_of(bits) << start;
  return (word & ~mask) | ((static_cast<std::uint64_t>(raw) << start) & mask);
}

void store_little_endian(std::uint64_t word, std::array<std::uint8_t, kMaxDataLength>& data) {
  for (std::size_t k = 0; k < kMaxDataLength; ++k) {
    data[k] = static_cast<std::uint8_t>(word >> (8U * k));
  }
}

}  // namespace

std::uint64_t little_endian(const std::array<std::uint8_t, kMaxDataLength>& data) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < kMaxDataLength; ++k) {
    v |= static_cast<std::uint64_t>(data[k]) << (8U * k);
  }
  return v;
}

std::int64_t field_of(std::uint64_t word, std::uint8_t start, std::uint8_t bits, bool is_signed) {
  const std::uint64_t v = (word >> start) & mask_of(bits);
  if (is_signed && bits < 64 && ((v >> (bits - 1U)) & 1U) != 0) {
    return static_cast<std::int64_t>(v | ~mask_of(bits));  // two's complement
  }
  return static_cast<std::int64_t>(v);
}

float DecodedFrame::value(std::uint8_t signal) const {
  const SignalDefinition& s = message->signals[signal];
  const auto r = static_cast<float>(raw[signal]);
  return (s.inverse_scale != 0.0F ? r / s.inverse_scale : r * s.scale) + s.offset;
}

std::int64_t raw_of(const SignalDefinition& s, float physical) {
  const float v = physical - s.offset;
  return static_cast<std::int64_t>(
      std::llround(s.inverse_scale != 0.0F ? v * s.inverse_scale : v / s.scale));
}

const MessageDefinition* message_in(const ProtocolDefinition& p, std::uint8_t command) {
  const std::int8_t index = command < kCommandCount ? p.message_by_command[command] : -1;
  return index < 0 ? nullptr : &p.messages[index];
}

FrameStatus decode(const ProtocolDefinition& p, const CanFrame& f, std::uint8_t node_id,
                   DecodedFrame& out) {
  if (f.extended || f.remote || f.error) {
    return FrameStatus::NotProtocol;
  }
  if (node_of(f.id) != node_id) {
    return FrameStatus::NotForThisNode;
  }
  const MessageDefinition* m = message_in(p, command_of(f.id));
  if (m == nullptr) {
    return FrameStatus::UnknownCommand;
  }
  if (f.length != m->length) {
    return FrameStatus::WrongLength;
  }
  DecodedFrame d;
  d.message = m;
  const std::uint64_t word = little_endian(f.data);  // read once: a frame per sample and node
  for (std::uint8_t k = 0; k < m->signal_count; ++k) {
    const SignalDefinition& s = m->signals[k];
    d.raw[k] = field_of(word, s.start, s.bits, s.is_signed);
    if (!in_range(s, d.raw[k])) {
      return FrameStatus::OutOfRange;
    }
  }
  out = d;
  return FrameStatus::Accepted;
}

bool encode_raw(const MessageDefinition* m, std::uint8_t node_id,
                const std::array<std::int64_t, kMaxSignals>& raw, CanFrame& f) {
  if (m == nullptr) {
    return false;
  }
  CanFrame out;
  out.id = frame_id(node_id, m->command);
  out.length = m->length;
  std::uint64_t word = 0;
  for (std::uint8_t k = 0; k < m->signal_count; ++k) {
    const SignalDefinition& s = m->signals[k];
    if (!in_range(s, raw[k])) {
      return false;
    }
    word = with_field(word, s.start, s.bits, raw[k]);
  }
  store_little_endian(word, out.data);
  f = out;
  return true;
}

}  // namespace slimo::firmware::protocol
