#include "can/protocol_source.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "firmware/protocol/protocol_definition.hpp"
#include "parameters/toml_reader.hpp"

namespace slimo::can {

namespace {

using parameters::TomlReader;
namespace fw = firmware::protocol;

bool identifier(const std::string& s) {
  return !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) != 0 || s[0] == '_') &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
         });
}

std::string optional_text(const TomlReader& r, const toml::table& t, std::string_view key,
                          std::string_view section) {
  return t.contains(key) ? r.text(t, key, section) : std::string();
}

std::int64_t bounded(const TomlReader& r, const toml::table& t, std::string_view key,
                     std::string_view section, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = r.integer(t, key, section);
  if (v < lo || v > hi) {
    r.fail(*t.get(key), fmt::format("'{}' in {} must be {} to {}", key, section, lo, hi));
  }
  return v;
}

const toml::array& array_of(const TomlReader& r, const toml::table& t, std::string_view key,
                            std::string_view section) {
  const toml::node* n = t.get(key);
  if (n == nullptr || !n->is_array()) {
    if (n == nullptr) {
      r.missing(t, section, key);
    }
    r.fail(*n, fmt::format("'{}' in {} must be an array", key, section));
  }
  return *n->as_array();
}

std::vector<std::string> names(const TomlReader& r, const toml::table& t, std::string_view key,
                               std::string_view section) {
  std::vector<std::string> out;
  for (const auto& item : array_of(r, t, key, section)) {
    if (!item.is_string()) {
      r.fail(item, fmt::format("'{}' in {} must hold strings", key, section));
    }
    out.push_back(*item.value<std::string>());
  }
  return out;
}

// The raw range a field of `bits` bits can hold.
std::pair<std::int64_t, std::int64_t> field_range(int bits, bool is_signed) {
  const std::int64_t span = std::int64_t{1} << bits;
  return is_signed ? std::pair{-span / 2, span / 2 - 1} : std::pair{std::int64_t{0}, span - 1};
}

void read_values(const TomlReader& r, const toml::table& t, const std::string& where,
                 SignalSource& s) {
  if (!t.contains("values")) {
    return;
  }
  const toml::table& values = r.table(t, "values", where);
  for (const auto& [key, node] : values) {
    std::int64_t v = 0;
    try {
      v = std::stoll(std::string(key.str()));
    } catch (const std::exception&) {
      r.fail(node, fmt::format("value names in {} must be keyed by integers, not '{}'", where,
                               key.str()));
    }
    if (v < s.raw_of(s.min) || v > s.raw_of(s.max) || !node.is_string() ||
        !identifier(*node.value<std::string>())) {
      r.fail(node, fmt::format("value {} of {} must be an identifier within [min, max]", v, where));
    }
    s.values.emplace_back(v, *node.value<std::string>());
  }
  std::sort(s.values.begin(), s.values.end());
}

// A true/false key, false when absent.
bool optional_flag(const TomlReader& r, const toml::table& t, const char* key,
                   const std::string& where) {
  if (!t.contains(key)) {
    return false;
  }
  const toml::node& n = *t.get(key);
  if (!n.is_boolean()) {
    r.fail(n, fmt::format("'{}' in {} must be true or false", key, where));
  }
  return *n.value<bool>();
}

// The quantities a "p.u." signal may be one per-unit of, for messages: all but the first, none.
std::string quantity_names() {
  const auto names = names_of<SignalQuantity>();
  return fmt::format("{}", fmt::join(std::next(names.begin()), names.end(), ", "));
}

// A per-unit signal says what it is one per-unit of, so that a decoded log converts it to SI:
// one with the unit "p.u." needs its `quantity`, and only it has one.
SignalQuantity read_quantity(const TomlReader& r, const toml::table& t, const std::string& where,
                             const SignalSource& s) {
  constexpr std::string_view kPerUnit = "p.u.";
  if (!t.contains("quantity")) {
    if (s.unit == kPerUnit) {
      r.fail(t, fmt::format("{} {}: a \"p.u.\" signal needs its 'quantity' ({})", where, s.name,
                            quantity_names()));
    }
    return SignalQuantity::none;
  }
  const std::string name = r.text(t, "quantity", where);
  const std::optional<SignalQuantity> q = parse_name<SignalQuantity>(name);
  if (!q || *q == SignalQuantity::none || s.unit != kPerUnit) {
    r.fail(*t.get("quantity"),
           fmt::format("{} {}: 'quantity' = '{}': a \"p.u.\" signal's quantity is one of {}", where,
                       s.name, name, quantity_names()));
  }
  return *q;
}

SignalSource read_signal(const TomlReader& r, const toml::table& t, const std::string& where) {
  r.only(t, where,
         {"name", "start", "bits", "signed", "scale", "offset", "min", "max", "unit", "comment",
          "values", "timing", "other_senders", "enum", "enum_header", "quantity"});
  SignalSource s;
  s.name = r.text(t, "name", where);
  if (!identifier(s.name)) {
    r.fail(*t.get("name"), fmt::format("signal name '{}' must be an identifier", s.name));
  }
  s.start = static_cast<int>(bounded(r, t, "start", where, 0, 63));
  s.bits = static_cast<int>(bounded(r, t, "bits", where, 1, 32));
  s.is_signed = optional_flag(r, t, "signed", where);
  s.processor_timing = optional_flag(r, t, "timing", where);
  s.counts_other_senders = optional_flag(r, t, "other_senders", where);
  s.scale = t.contains("scale") ? r.real(t, "scale", where) : 1.0;
  s.offset = t.contains("offset") ? r.real(t, "offset", where) : 0.0;
  if (!(s.scale > 0.0)) {
    r.fail(*t.get("scale"), fmt::format("'scale' in {} must be > 0", where));
  }
  s.min = r.real(t, "min", where);
  s.max = r.real(t, "max", where);
  const auto [lo, hi] = field_range(s.bits, s.is_signed);
  if (s.min > s.max || s.raw_of(s.min) < lo || s.raw_of(s.max) > hi) {
    r.fail(t, fmt::format("{}: [min, max] = [{}, {}] does not fit {} {} bits at scale {}", where,
                          s.min, s.max, s.is_signed ? "signed" : "unsigned", s.bits, s.scale));
  }
  s.unit = optional_text(r, t, "unit", where);
  s.quantity = read_quantity(r, t, where, s);
  s.comment = optional_text(r, t, "comment", where);
  read_values(r, t, where, s);
  s.firmware_enum = optional_text(r, t, "enum", where);
  s.enum_header = optional_text(r, t, "enum_header", where);
  if (s.firmware_enum.empty() != s.enum_header.empty() ||
      (!s.firmware_enum.empty() && s.values.empty())) {
    r.fail(t, fmt::format("{} {}: 'enum' needs 'enum_header' and 'values'", where, s.name));
  }
  return s;
}

void check_layout(const TomlReader& r, const toml::table& t, const MessageSource& m) {
  std::uint64_t used = 0;
  std::set<std::string> seen;
  for (const auto& s : m.signals) {
    if (s.start + s.bits > m.length * 8) {
      r.fail(t, fmt::format("message {}: signal {} (bits {}..{}) lies outside its {} bytes", m.name,
                            s.name, s.start, s.start + s.bits - 1, m.length));
    }
    const std::uint64_t mask = ((s.bits == 64 ? 0 : (std::uint64_t{1} << s.bits)) - 1U) << s.start;
    if ((used & mask) != 0 || !seen.insert(s.name).second) {
      r.fail(t, fmt::format("message {}: signal {} overlaps another or repeats its name", m.name,
                            s.name));
    }
    used |= mask;
  }
}

MessageSource read_message(const TomlReader& r, const toml::table& t,
                           const std::vector<std::string>& nodes) {
  r.only(t, "message",
         {"name", "command", "length", "sender", "receivers", "cycle_ms", "comment", "signals"});
  MessageSource m;
  m.name = r.text(t, "name", "message");
  if (!identifier(m.name)) {
    r.fail(*t.get("name"), fmt::format("message name '{}' must be an identifier", m.name));
  }
  const std::string where = "message " + m.name;
  m.command = static_cast<int>(bounded(r, t, "command", where, 0, fw::kCommandCount - 1));
  m.length = static_cast<int>(bounded(r, t, "length", where, 0, 8));
  m.sender = r.text(t, "sender", where);
  m.receivers = names(r, t, "receivers", where);
  for (const auto& node : m.receivers) {
    if (std::find(nodes.begin(), nodes.end(), node) == nodes.end()) {
      r.fail(*t.get("receivers"), fmt::format("{}: unknown node '{}'", where, node));
    }
  }
  if (std::find(nodes.begin(), nodes.end(), m.sender) == nodes.end()) {
    r.fail(*t.get("sender"), fmt::format("{}: unknown node '{}'", where, m.sender));
  }
  m.cycle_ms =
      t.contains("cycle_ms") ? static_cast<int>(bounded(r, t, "cycle_ms", where, 0, 65535)) : 0;
  m.comment = optional_text(r, t, "comment", where);
  const toml::array& signals = array_of(r, t, "signals", where);
  if (signals.size() > static_cast<std::size_t>(fw::kMaxSignals)) {
    r.fail(*t.get("signals"), fmt::format("{}: at most {} signals", where, fw::kMaxSignals));
  }
  for (const auto& item : signals) {
    if (!item.is_table()) {
      r.fail(item, fmt::format("the signals of {} must be tables", where));
    }
    m.signals.push_back(read_signal(r, *item.as_table(), where + " signal"));
  }
  check_layout(r, t, m);
  return m;
}

// ---- generation -------------------------------------------------------------------------

std::string number_text(double v) {
  return fmt::format("{}", v);
}

std::string float_literal(double v) {
  std::string s = number_text(v);
  if (s.find_first_of(".e") == std::string::npos) {
    s += ".0";
  }
  return s + "F";
}

std::string camel(const std::string& snake) {
  std::string out;
  bool upper = true;
  for (const char c : snake) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

// A value table as an enum for the code (ParameterStatusResult, BoardClockSource, ...), or,
// for a signal that carries a firmware enum, the compiler's proof that the enum has these
// names and values.
void write_values(std::string& out, const MessageSource& m, const SignalSource& s) {
  if (!s.firmware_enum.empty()) {
    out += fmt::format("// {}.{} carries {} ({}): the same names and values.\n", m.name, s.name,
                       s.firmware_enum, s.enum_header);
    for (const auto& [v, name] : s.values) {
      out += fmt::format("static_assert(static_cast<std::int64_t>({}::{}) == {});\n",
                         s.firmware_enum, name, v);
    }
    return;
  }
  out += fmt::format("enum class {}{} : std::int64_t {{\n", m.name, camel(s.name));
  for (const auto& [v, name] : s.values) {
    out += fmt::format("  {} = {},\n", name, v);
  }
  out += "};\n";
}

void write_signal_tables(std::string& out, const MessageSource& m) {
  for (const auto& s : m.signals) {
    if (!s.values.empty()) {
      write_values(out, m, s);
    }
  }
  if (m.signals.empty()) {
    return;  // a request without data: its message points at no table
  }
  out += fmt::format("inline constexpr SignalDefinition k{}Signals[] = {{\n", m.name);
  for (const auto& s : m.signals) {
    out +=
        fmt::format("    {{{}, {}, {}, {}, {}, {}, {}, {}}},\n", s.start, s.bits,
                    s.is_signed ? "true" : "false", float_literal(s.scale), float_literal(s.offset),
                    float_literal(s.inverse_scale()), s.raw_of(s.min), s.raw_of(s.max));
  }
  out += "};\n";
  out += fmt::format("namespace signal::{} {{\n", m.name);
  for (std::size_t k = 0; k < m.signals.size(); ++k) {
    out += fmt::format("inline constexpr std::uint8_t {} = {};\n", m.signals[k].name, k);
  }
  out += fmt::format("}}  // namespace signal::{}\n\n", m.name);
}

std::string includes(const ProtocolSource& p) {
  std::set<std::string> headers{"firmware/protocol/protocol_definition.hpp"};
  for (const auto& m : p.messages) {
    for (const auto& s : m.signals) {
      if (!s.enum_header.empty()) {
        headers.insert(s.enum_header);
      }
    }
  }
  std::string out;
  for (const auto& h : headers) {
    out += fmt::format("#include \"{}\"\n", h);
  }
  return out;
}

std::string namespace_of(const ProtocolSource& p) {
  return "slimo::firmware::protocol" + (p.cpp_namespace.empty() ? "" : "::" + p.cpp_namespace);
}

// The commands' enum: Command for the definition without a namespace, SilBridgeCommand for
// `sil_bridge`, so that no two types share a name.
std::string command_enum(const ProtocolSource& p) {
  return camel(p.cpp_namespace) + "Command";
}

ProtocolSource read_root(const TomlReader& r, const toml::table& root) {
  r.only(root, "top level", {"protocol", "message"});
  const toml::table& head = r.table(root, "protocol", "top level");
  r.only(head, "protocol", {"name", "version", "bitrate", "nodes", "namespace"});
  ProtocolSource p;
  p.file = std::filesystem::path(r.file()).filename().string();
  p.name = r.text(head, "name", "protocol");
  p.version = static_cast<int>(bounded(r, head, "version", "protocol", 1, 65535));
  p.bitrate = bounded(r, head, "bitrate", "protocol", 10000, 1000000);
  p.nodes = names(r, head, "nodes", "protocol");
  p.cpp_namespace = optional_text(r, head, "namespace", "protocol");
  if (!p.cpp_namespace.empty() && !identifier(p.cpp_namespace)) {
    r.fail(*head.get("namespace"), "'namespace' in protocol must be an identifier");
  }
  std::set<int> commands;
  std::set<std::string> message_names;
  for (const auto& item : array_of(r, root, "message", "top level")) {
    const toml::table& t = *item.as_table();
    MessageSource m = read_message(r, t, p.nodes);
    if (!commands.insert(m.command).second || !message_names.insert(m.name).second) {
      r.fail(t, fmt::format("message {}: its name or command {} is used twice", m.name, m.command));
    }
    p.messages.push_back(std::move(m));
  }
  std::sort(p.messages.begin(), p.messages.end(),
            [](const auto& a, const auto& b) { return a.command < b.command; });
  return p;
}

}  // namespace

double SignalSource::inverse_scale() const {
  const double inverse = std::round(1.0 / scale);
  return std::abs(inverse * scale - 1.0) < 1e-12 && inverse < 16777216.0 ? inverse : 0.0;
}

std::int64_t SignalSource::raw_of(double physical) const {
  return std::llround((physical - offset) / scale);
}

double SignalSource::value_of(std::int64_t raw) const {
  const double inverse = inverse_scale();
  const auto r = static_cast<double>(raw);
  return (inverse != 0.0 ? r / inverse : r * scale) + offset;
}

const std::string* SignalSource::value_name(std::int64_t raw) const {
  const auto it =
      std::find_if(values.begin(), values.end(), [raw](const auto& v) { return v.first == raw; });
  return it == values.end() ? nullptr : &it->second;
}

const SignalSource* MessageSource::signal(std::string_view wanted) const {
  const auto it = std::find_if(signals.begin(), signals.end(),
                               [wanted](const auto& s) { return s.name == wanted; });
  return it == signals.end() ? nullptr : &*it;
}

const MessageSource* ProtocolSource::message(int command) const {
  const auto it = std::find_if(messages.begin(), messages.end(),
                               [command](const auto& m) { return m.command == command; });
  return it == messages.end() ? nullptr : &*it;
}

ProtocolSource read_protocol(const std::filesystem::path& path) {
  const TomlReader r(path.string());
  return read_root(r, r.parse());
}

ProtocolSource read_protocol_text(std::string_view text, const std::string& file) {
  const TomlReader r(file);
  try {
    return read_root(r, toml::parse(text, file));
  } catch (const toml::parse_error& e) {
    throw parameters::ParameterFileError(
        fmt::format("{}:{}: {}", file, e.source().begin.line, e.description()));
  }
}

std::string generate_tables_header(const ProtocolSource& p) {
  std::string out = fmt::format(
      "// Generated from firmware/protocol/{} by slimo-protocol-gen: do not edit.\n"
      "// A test regenerates this file and compares it with the committed one.\n"
      "// clang-format off\n"
      "#pragma once\n\n#include <cstdint>\n\n{}\n"
      "namespace {} {{\n\n"
      "enum class {} : std::uint8_t {{\n",
      p.file, includes(p), namespace_of(p), command_enum(p));
  for (const auto& m : p.messages) {
    out += fmt::format("  {} = {},\n", m.name, m.command);
  }
  out += "};\n\n";
  for (const auto& m : p.messages) {
    write_signal_tables(out, m);
  }
  out += "inline constexpr MessageDefinition kMessages[] = {\n";
  for (const auto& m : p.messages) {
    const std::string table = m.signals.empty() ? "nullptr" : fmt::format("k{}Signals", m.name);
    out += fmt::format("    {{{}, {}, {}, {}}},  // {}\n", m.command, m.length, table,
                       m.signals.size(), m.name);
  }
  out += "};\n\ninline constexpr std::int8_t kMessageByCommand[kCommandCount] = {";
  for (int c = 0; c < static_cast<int>(fw::kCommandCount); ++c) {
    const auto it = std::find_if(p.messages.begin(), p.messages.end(),
                                 [c](const auto& m) { return m.command == c; });
    out += fmt::format("{}{}", c == 0 ? "" : ", ",
                       it == p.messages.end() ? -1 : it - p.messages.begin());
  }
  out += fmt::format(
      "}};\n\ninline constexpr ProtocolDefinition kProtocol{{kMessages, {}, kMessageByCommand}};\n"
      "// The definition a command belongs to (message_of and encode_raw find it by the type).\n"
      "[[nodiscard]] constexpr const ProtocolDefinition& definition_of({}) {{\n"
      "  return kProtocol;\n}}\n\n}}  // namespace {}\n",
      p.messages.size(), command_enum(p), namespace_of(p));
  return out;
}

}  // namespace slimo::can
