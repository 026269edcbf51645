#include "can/dbc_writer.hpp"

#include <fmt/format.h>

#include "firmware/protocol/protocol_tables.hpp"

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;

// DBC receivers are comma-separated; the tables keep them space-separated.
std::string commas(const char* names) {
  std::string s = names;
  for (char& c : s) {
    c = c == ' ' ? ',' : c;
  }
  return s;
}

std::string signal_line(const fw::SignalDefinition& s, const char* receivers) {
  // SG_ name : start|length@1+ (scale,offset) [min|max] "unit" receivers  (@1: little endian)
  return fmt::format(" SG_ {} : {}|{}@1{} ({},{}) [{}|{}] \"{}\" {}\n", s.name, s.start, s.bits,
                     s.is_signed ? '-' : '+', s.scale_text, s.offset_text, s.min_text, s.max_text,
                     s.unit, commas(receivers));
}

}  // namespace

std::string dbc_text(std::uint8_t node_id) {
  const fw::ProtocolDefinition& p = fw::kProtocol;
  std::string out = fmt::format(
      "VERSION \"{} {}\"\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\nBS_:\n\n"
      "BU_: {}\n\n",
      p.name, p.version, p.nodes);
  for (std::uint8_t k = 0; k < p.message_count; ++k) {
    const fw::MessageDefinition& m = p.messages[k];
    out += fmt::format("BO_ {} {}: {} {}\n", fw::frame_id(node_id, m.command), m.name, m.length,
                       m.sender);
    for (std::uint8_t j = 0; j < m.signal_count; ++j) {
      out += signal_line(m.signals[j], m.receivers);
    }
    out += "\n";
  }
  out += fmt::format(
      "CM_ \"{} CAN protocol {}, drive node {}: id = node * 32 + command; {} bit/s\";\n", p.name,
      p.version, node_id, p.bitrate);
  for (std::uint8_t k = 0; k < p.message_count; ++k) {
    const fw::MessageDefinition& m = p.messages[k];
    const std::uint32_t id = fw::frame_id(node_id, m.command);
    out += fmt::format("CM_ BO_ {} \"{}\";\n", id, m.comment);
    for (std::uint8_t j = 0; j < m.signal_count; ++j) {
      out += fmt::format("CM_ SG_ {} {} \"{}\";\n", id, m.signals[j].name, m.signals[j].comment);
    }
  }
  out += "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\nBA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n";
  for (std::uint8_t k = 0; k < p.message_count; ++k) {
    const fw::MessageDefinition& m = p.messages[k];
    if (m.cycle_ms > 0) {
      out += fmt::format("BA_ \"GenMsgCycleTime\" BO_ {} {};\n", fw::frame_id(node_id, m.command),
                         m.cycle_ms);
    }
  }
  for (std::uint8_t k = 0; k < p.message_count; ++k) {
    const fw::MessageDefinition& m = p.messages[k];
    for (std::uint8_t j = 0; j < m.signal_count; ++j) {
      const fw::SignalDefinition& s = m.signals[j];
      if (s.value_count == 0) {
        continue;
      }
      out += fmt::format("VAL_ {} {}", fw::frame_id(node_id, m.command), s.name);
      for (std::uint8_t v = 0; v < s.value_count; ++v) {
        out += fmt::format(" {} \"{}\"", s.values[v].value, s.values[v].name);
      }
      out += " ;\n";
    }
  }
  return out;
}

}  // namespace slimo::can
