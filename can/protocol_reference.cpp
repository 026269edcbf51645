#include "can/protocol_reference.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "firmware/protocol/protocol_definition.hpp"

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;

// A table cell: a '|' in the text would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    out += c == '|' ? std::string("\\|") : std::string(1, c);
  }
  return out;
}

// GitHub's heading anchor of a message name (identifiers: lower case is enough).
std::string anchor(const std::string& name) {
  std::string out = name;
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string period(const MessageSource& m) {
  return m.cycle_ms > 0 ? fmt::format("{} ms", m.cycle_ms) : std::string("on event");
}

std::string direction(const MessageSource& m) {
  return fmt::format("{} → {}", m.sender, fmt::join(m.receivers, ", "));
}

std::string value_names(const SignalSource& s) {
  std::string out;
  for (const auto& [v, name] : s.values) {
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ", v, name);
  }
  return out;
}

std::string signal_row(const SignalSource& s) {
  const std::string comment =
      s.comment + (s.processor_timing ? " (processor timing: a replay does not compare it)" : "") +
      (s.counts_other_senders ? " (counts other senders' frames: a replay does not compare it)"
                              : "");
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} … {} | {} | {} | {} |\n", s.name, s.start,
                     s.bits, s.is_signed ? "signed" : "unsigned", s.scale, s.offset, s.min, s.max,
                     cell(s.unit), value_names(s), cell(comment));
}

std::string message_section(const MessageSource& m, std::uint8_t node_id) {
  std::string out =
      fmt::format("### {}\n\nId {} (command {}), {} byte{}, {}, {}. {}\n\n", m.name,
                  fw::frame_id(node_id, static_cast<std::uint8_t>(m.command)), m.command, m.length,
                  m.length == 1 ? "" : "s", direction(m), period(m), m.comment);
  if (m.signals.empty()) {
    return out + "No data.\n\n";
  }
  out +=
      "| signal | start bit | length | type | scale | offset | range | unit | values | "
      "description |\n| --- | ---: | ---: | --- | ---: | ---: | --- | --- | --- | --- |\n";
  for (const auto& s : m.signals) {
    out += signal_row(s);
  }
  return out + "\n";
}

}  // namespace

std::string markdown_reference(const ProtocolSource& p, std::uint8_t node_id) {
  std::string out = fmt::format(
      "# The {} CAN protocol, version {}\n\n"
      "<!-- Generated from firmware/protocol/{} by slimo-protocol-gen: do not edit. -->\n\n"
      "Classic CAN at {} bit/s, 11-bit identifiers `node_id * 32 + command` (the ids below are "
      "node {}'s). Every signal is a little-endian bit field (DBC `@1`) holding a scaled "
      "integer, physical = raw * scale + offset; a frame of another length, or with a value "
      "outside its range, is refused.\n\n"
      "## Messages\n\n| id | command | message | from → to | length | period | description |\n"
      "| ---: | ---: | --- | --- | ---: | --- | --- |\n",
      p.name, p.version, p.file, p.bitrate, node_id);
  for (const auto& m : p.messages) {
    out += fmt::format("| {} | {} | [{}](#{}) | {} | {} | {} | {} |\n",
                       fw::frame_id(node_id, static_cast<std::uint8_t>(m.command)), m.command,
                       m.name, anchor(m.name), direction(m), m.length, period(m), cell(m.comment));
  }
  out += "\n## Signals\n\n";
  for (const auto& m : p.messages) {
    out += message_section(m, node_id);
  }
  out.pop_back();  // one newline at the end
  return out;
}

}  // namespace slimo::can
