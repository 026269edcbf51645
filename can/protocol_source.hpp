// A CAN protocol definition (firmware/protocol/protocol.toml, the host <-> drive protocol, or
// sil_bridge.toml, the SIL bridge's), read and checked on the host, and the firmware tables
// generated from it (protocol_tables.hpp, sil_bridge_tables.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/enum_names.hpp"

namespace slimo::can {

// What one per-unit of a per-unit signal (unit "p.u.") is: the definition's `quantity`, which
// `slimo decode --units si` converts on a plant's bases (docs/units.md).
enum class SignalQuantity : std::uint8_t {
  none,               // not per-unit: a flag, a code, a counter, a time
  position,           // theta: Theta_n
  speed,              // n: Omega_n
  current_reference,  // w_1 and the limiter chain's e_n, w_n, e_1: k_i I_n (i = w / k_i)
  current,            // a measured current i: I_n
  set_point,          // theta_c, e, x_R: Theta_n, or Omega_n when the set points are speeds
};

struct SignalSource {
  std::string name;
  int start = 0;
  int bits = 0;
  bool is_signed = false;
  double scale = 1.0, offset = 0.0, min = 0.0, max = 0.0;
  std::string unit, comment;
  SignalQuantity quantity = SignalQuantity::none;  // given for every "p.u." signal, only them
  std::vector<std::pair<std::int64_t, std::string>> values;  // value tables (DBC VAL_)
  bool processor_timing = false;  // `timing = true`: measured by the processor (replays skip it)
  // `other_senders = true`: counts what every sender put on the bus (replays skip it too).
  bool counts_other_senders = false;
  // `enum = "firmware::FaultCode"`: the values are that firmware enum's (names and numbers),
  // declared in `enum_header`; the tables check it at compile time.
  std::string firmware_enum, enum_header;
  [[nodiscard]] std::int64_t raw_of(double physical) const;  // round((v - offset) / scale)
  // raw * scale + offset, as raw / inverse_scale() when that is exact, so that a decimal scale
  // gives the double nearest the decimal value (raw 1234 at 1e-4: 0.1234).
  [[nodiscard]] double value_of(std::int64_t raw) const;
  // The value table's name of raw (DBC VAL_), or null when it names none.
  [[nodiscard]] const std::string* value_name(std::int64_t raw) const;
  // 1/scale when it is a whole number a float holds exactly, else 0.
  [[nodiscard]] double inverse_scale() const;
};

struct MessageSource {
  std::string name;
  int command = 0;
  int length = 0;
  std::string sender;
  std::vector<std::string> receivers;
  int cycle_ms = 0;
  std::string comment;
  std::vector<SignalSource> signals;
  [[nodiscard]] const SignalSource* signal(std::string_view name) const;  // null if none
};

struct ProtocolSource {
  std::string file;           // the definition's file name, for the generated files' heads
  std::string cpp_namespace;  // the tables' namespace inside slimo::firmware::protocol, or ""
  std::string name;
  int version = 1;
  std::int64_t bitrate = 0;
  std::vector<std::string> nodes;
  std::vector<MessageSource> messages;                            // in command order
  [[nodiscard]] const MessageSource* message(int command) const;  // null if none
};

// Reads and checks the definition; throws parameters::ParameterFileError "file:line: reason"
// for an unknown key, a duplicate name or command, overlapping signals, a field outside its
// frame, a range its bits cannot hold, an unknown node, or a "p.u." signal without its
// `quantity` (or a quantity on another).
[[nodiscard]] ProtocolSource read_protocol(const std::filesystem::path& path);
// The same from the definition's text (one built into slimo); `file` names it in errors.
[[nodiscard]] ProtocolSource read_protocol_text(std::string_view text, const std::string& file);

// The C++ header of constexpr tables the firmware's codec runs on.
[[nodiscard]] std::string generate_tables_header(const ProtocolSource& p);

}  // namespace slimo::can

namespace slimo {

// The names of `quantity = ...` in a definition.
template <>
struct EnumNames<can::SignalQuantity> {
  static constexpr std::array entries{
      EnumName{can::SignalQuantity::none, "none"},
      EnumName{can::SignalQuantity::position, "position"},
      EnumName{can::SignalQuantity::speed, "speed"},
      EnumName{can::SignalQuantity::current_reference, "current_reference"},
      EnumName{can::SignalQuantity::current, "current"},
      EnumName{can::SignalQuantity::set_point, "set_point"},
  };
};

}  // namespace slimo
