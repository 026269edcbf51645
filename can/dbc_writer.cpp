#include "can/dbc_writer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "firmware/protocol/protocol_definition.hpp"

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;

std::uint32_t id_of(const MessageSource& m, std::uint8_t node_id) {
  return fw::frame_id(node_id, static_cast<std::uint8_t>(m.command));
}

std::string signal_line(const SignalSource& s, const MessageSource& m) {
  // SG_ name : start|length@1+ (scale,offset) [min|max] "unit" receivers  (@1: little endian)
  return fmt::format(" SG_ {} : {}|{}@1{} ({},{}) [{}|{}] \"{}\" {}\n", s.name, s.start, s.bits,
                     s.is_signed ? '-' : '+', s.scale, s.offset, s.min, s.max, s.unit,
                     fmt::join(m.receivers, ","));
}

std::string comments(const ProtocolSource& p, std::uint8_t node_id) {
  std::string out = fmt::format(
      "CM_ \"{} CAN protocol {}, drive node {}: id = node * 32 + command; {} bit/s\";\n", p.name,
      p.version, node_id, p.bitrate);
  for (const auto& m : p.messages) {
    out += fmt::format("CM_ BO_ {} \"{}\";\n", id_of(m, node_id), m.comment);
    for (const auto& s : m.signals) {
      out += fmt::format("CM_ SG_ {} {} \"{}\";\n", id_of(m, node_id), s.name, s.comment);
    }
  }
  return out;
}

std::string attributes_and_values(const ProtocolSource& p, std::uint8_t node_id) {
  std::string out =
      "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\nBA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n";
  for (const auto& m : p.messages) {
    if (m.cycle_ms > 0) {
      out += fmt::format("BA_ \"GenMsgCycleTime\" BO_ {} {};\n", id_of(m, node_id), m.cycle_ms);
    }
  }
  for (const auto& m : p.messages) {
    for (const auto& s : m.signals) {
      if (s.values.empty()) {
        continue;
      }
      out += fmt::format("VAL_ {} {}", id_of(m, node_id), s.name);
      for (const auto& [v, name] : s.values) {
        out += fmt::format(" {} \"{}\"", v, name);
      }
      out += " ;\n";
    }
  }
  return out;
}

}  // namespace

std::string dbc_text(const ProtocolSource& p, std::uint8_t node_id) {
  std::string out = fmt::format(
      "VERSION \"{} {}\"\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\nBS_:\n\n"
      "BU_: {}\n\n",
      p.name, p.version, fmt::join(p.nodes, " "));
  for (const auto& m : p.messages) {
    out += fmt::format("BO_ {} {}: {} {}\n", id_of(m, node_id), m.name, m.length, m.sender);
    for (const auto& s : m.signals) {
      out += signal_line(s, m);
    }
    out += "\n";
  }
  return out + comments(p, node_id) + attributes_and_values(p, node_id);
}

}  // namespace slimo::can
