#include "cli/decode_command.hpp"
#include "cli/command_errors.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "can/log_decoder.hpp"
#include "cli/design_options.hpp"
#include "cli/plant_options.hpp"
#include "firmware/protocol/protocol_definition.hpp"
#include "firmware/structures.hpp"
#include "io/output_file.hpp"
#include "io/output_paths.hpp"
#include "plant_models/per_unit_bases.hpp"
#include "sil/output_units.hpp"

namespace slimo::cli {

namespace {

struct DecodeOptions {
  std::string log;
  std::vector<std::string> dbc;
  int node = 1;
  bool csv = false;
  bool json = false;
  std::string out;
  std::string units = "pu";
  std::optional<std::string> plant;  // the bases of --units si, as for slimo sil
  std::vector<std::string> set;
  [[nodiscard]] bool si() const { return units == "si"; }
};

// What --units si converts on: the plant's bases and what the drive ran, k_i (i = w / k_i)
// and whether its set points are speeds. The drive's parameter set in the log says; a log
// without one (a bench recording started after it) is taken as the designs' k_i = 1 and
// positions, and said so.
struct SiBasis {
  std::string plant;
  plant_models::PerUnitBases bases;
  sil::OutputUnits units;  // the SIL's conventions for its trace, on these bases
  double k_i = 1.0;
  bool speed_set_points = false;
  bool from_log = false;
};

constexpr std::string_view kCsvHeader = "time_s,interface,id,message,sender,signal,value,unit\n";

// Seconds with the log's six decimals, exactly: the log's times are whole microseconds.
std::string time_text(std::int64_t time_us) {
  return fmt::format("{}.{:06}", time_us / 1'000'000, time_us % 1'000'000);
}

// The id as candump prints it, after "0x": hex for every reader (a spreadsheet reads "023" as
// the number 23).
std::string id_text(const can::CanFrame& f) {
  return "0x" + can::candump_id(f);
}

std::string text_line(const can::DecodedLogFrame& f) {
  const can::FrameDecoding& d = f.decoding;
  std::string line = fmt::format("{}  {}  {}", time_text(f.logged.time_us), f.logged.interface,
                                 id_text(f.logged.frame));
  if (d.message == nullptr) {
    return line +
           fmt::format("  unknown: {}  data={}\n", d.unknown, can::candump_data(f.logged.frame));
  }
  line += fmt::format("  {}  {}", d.message->name, d.message->sender);
  for (const auto& s : d.signals) {
    line += fmt::format("  {}={}", s.definition->name, can::value_text(s));
  }
  return line + "\n";
}

// A CSV field, quoted when it holds a separator, a quote or a line break (RFC 4180): an
// interface or a unit of someone else's DBC may.
std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    return std::string(text);
  }
  std::string quoted = "\"";
  for (const char c : text) {
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return quoted + "\"";
}

// One row per signal; a frame without signals (unknown, or a message that has none) is one row
// with them empty, so that the table holds every frame.
std::string csv_rows(const can::DecodedLogFrame& f) {
  const can::FrameDecoding& d = f.decoding;
  const std::string frame = fmt::format("{},{},{}", time_text(f.logged.time_us),
                                        csv_field(f.logged.interface), id_text(f.logged.frame));
  if (d.message == nullptr) {
    return frame + ",,,,,\n";
  }
  const std::string message =
      fmt::format("{},{},{}", frame, csv_field(d.message->name), csv_field(d.message->sender));
  if (d.signals.empty()) {
    return message + ",,,\n";
  }
  std::string rows;
  for (const auto& s : d.signals) {
    rows += fmt::format("{},{},{},{}\n", message, csv_field(s.definition->name),
                        can::number_text(s), csv_field(s.definition->unit));
  }
  return rows;
}

nlohmann::json signals_json(const can::FrameDecoding& d) {
  nlohmann::json signals = nlohmann::json::object();
  for (const auto& s : d.signals) {
    nlohmann::json v{
        {"value", can::whole_number(s) ? nlohmann::json(s.raw) : nlohmann::json(s.value)},
        {"unit", s.definition->unit}};
    if (const std::string* name = s.definition->value_name(s.raw)) {
      v["label"] = *name;
    }
    signals[s.definition->name] = v;
  }
  return signals;
}

nlohmann::json frame_json(const can::DecodedLogFrame& f) {
  const can::FrameDecoding& d = f.decoding;
  nlohmann::json j{{"time_s", static_cast<double>(f.logged.time_us) / 1e6},
                   {"line", f.line},
                   {"interface", f.logged.interface},
                   {"id", id_text(f.logged.frame)},
                   {"signals", signals_json(d)}};
  if (d.message == nullptr) {
    j["message"] = nullptr;
    j["sender"] = nullptr;
    j["unknown"] = d.unknown;
    j["data"] = can::candump_data(f.logged.frame);
  } else {
    j["message"] = d.message->name;
    j["sender"] = d.message->sender;
  }
  return j;
}

nlohmann::json counts_json(const can::DecodedLog& log) {
  nlohmann::json rejected = nlohmann::json::object();
  for (std::size_t k = 0; k < can::kRejectionKinds; ++k) {
    rejected[std::string(can::describe(static_cast<can::Rejection>(k)))] = log.rejected.counts[k];
  }
  return {{"lines", log.lines},
          {"frames", log.frames.size()},
          {"decoded", log.decoded},
          {"unknown", log.unknown},
          {"rejected", rejected}};
}

nlohmann::json basis_json(const SiBasis& b) {
  return {{"plant", b.plant},
          {"Theta_n_rad", b.bases.position_rad},
          {"Omega_n_rad_s", b.bases.speed_rad_s},
          {"I_n_A", b.bases.current_A},
          {"k_i", b.k_i},
          {"set_points", b.speed_set_points ? "speed" : "position"},
          {"drive_parameters", b.from_log ? "log" : "assumed"}};
}

// A log's interface names and a DBC's units are bytes, not always UTF-8: replaced, never fatal.
// The value as nlohmann's dump(2) writes it `level` levels deep: its later lines indented.
void append_dump(std::string& out, const nlohmann::json& value, int level) {
  const std::string text = value.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::string indent(static_cast<std::size_t>(2 * level), ' ');
  for (const char c : text) {
    out += c;
    if (c == '\n') {
      out += indent;
    }
  }
}

// The whole object, as one dump(2) would write it, but each frame built and written in turn:
// a long log never holds the tree of all its frames (ten times the log's size), only the text.
std::string json_text(const can::DecodedLog& log, const SiBasis* si) {
  nlohmann::json listed = nlohmann::json::array();
  for (const auto& r : log.first_rejected) {
    listed.push_back(
        {{"line", r.line}, {"reason", can::describe(r.error.reason)}, {"detail", r.error.detail}});
  }
  nlohmann::json j{{"frames", nullptr}, {"counts", counts_json(log)}, {"rejected_lines", listed}};
  if (si != nullptr) {
    j["units"] = "si";
    j["si_basis"] = basis_json(*si);
  }
  std::string out = "{";
  const char* separator = "\n";
  for (const auto& [key, value] : j.items()) {  // in key order, as dump() writes them
    out += fmt::format("{}  \"{}\": ", separator, key);
    separator = ",\n";
    if (key != "frames") {
      append_dump(out, value, 1);
      continue;
    }
    if (log.frames.empty()) {
      out += "[]";
      continue;
    }
    out += "[";
    const char* item = "\n    ";
    for (const auto& f : log.frames) {
      out += item;
      item = ",\n    ";
      append_dump(out, frame_json(f), 2);
    }
    out += "\n  ]";
  }
  return out + "\n}\n";
}

std::string formatted(const DecodeOptions& o, const can::DecodedLog& log, const SiBasis* si) {
  if (o.json) {
    return json_text(log, si);
  }
  std::string out = o.csv ? std::string(kCsvHeader) : std::string();
  for (const auto& f : log.frames) {
    out += o.csv ? csv_rows(f) : text_line(f);
  }
  return out;
}

std::string reasons_text(const can::Rejections& r) {
  std::vector<std::string> reasons;
  for (std::size_t k = 0; k < can::kRejectionKinds; ++k) {
    if (r.counts[k] > 0) {
      reasons.push_back(
          fmt::format("{} {}", r.counts[k], can::describe(static_cast<can::Rejection>(k))));
    }
  }
  return reasons.empty() ? std::string() : fmt::format(" ({})", fmt::join(reasons, ", "));
}

// A log's bytes in a message on stderr, control characters written \xNN: a line of binary
// garbage, or one made to, must not drive the terminal (escape sequences).
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    out += byte < 0x20 || byte == 0x7F ? fmt::format("\\x{:02X}", byte) : std::string(1, c);
  }
  return out;
}

// The output is complete all the same; stderr says what it lacks: the rejected lines (the first
// few; --json lists them in its output) and one line of counts.
void report_incomplete(const DecodeOptions& o, const can::DecodedLog& log) {
  if (!o.json) {
    for (const auto& r : log.first_rejected) {
      std::cerr << "slimo decode: " << printable(can::CandumpError(o.log, r.line, r.error).what())
                << "\n";
    }
    if (const auto unlisted = log.rejected.total() - log.first_rejected.size(); unlisted > 0) {
      std::cerr << fmt::format("slimo decode: {}: {} more rejected lines not listed\n", o.log,
                               unlisted);
    }
  }
  report_failure("decode", kExitDivergence,
                 fmt::format("{}: not every frame decoded: {} of {} frames unknown, {} of {} "
                             "lines rejected{}",
                             o.log, log.unknown, log.frames.size(), log.rejected.total(), log.lines,
                             reasons_text(log.rejected)));
}

// No output on an input: --out naming the log or a DBC would overwrite it.
void check_paths(const DecodeOptions& o) {
  io::check_distinct({{"the log", o.log}, {"--out", o.out}});
  for (const auto& dbc : o.dbc) {
    io::check_distinct({{"--dbc", dbc}, {"--out", o.out}});
  }
}

// The plant whose bases --units si converts on, built as slimo sil builds it; --plant and
// --set without --units si would be ignored, and a state-space plant has no bases: refused.
std::optional<plant_models::PlantParameters> si_plant(const DecodeOptions& o) {
  if (!o.si()) {
    if (o.plant || !o.set.empty()) {
      throw std::runtime_error(
          "--plant and --set give the bases of --units si: add --units si (decode shows the "
          "per-unit values otherwise)");
    }
    return std::nullopt;
  }
  const std::string name = o.plant.value_or(*design_defaults().plant);
  plant_models::PlantParameters p = build_plant(name, parse_plant_set(o.set));
  if (p.kind == plant_models::PlantKind::StateSpace) {
    throw std::runtime_error(fmt::format(
        "--units si: the plant {} is a state-space plant, which has no nominal values to "
        "convert the per-unit signals on; decode per-unit (--units pu)",
        name));
  }
  return p;
}

// The drive's set holds its plant's T_theta = Theta_n / Omega_n: a log of another plant (a
// maxon run decoded on the default rigid bench) would be converted on the wrong bases.
void check_same_plant(const plant_models::PlantParameters& p, const firmware::ParameterSet& ran,
                      const std::string& log_name) {
  constexpr double kFloatTolerance = 1e-6;  // the set holds the plant's value as a float
  if (std::abs(ran.T_theta - p.T_theta) > kFloatTolerance * std::abs(p.T_theta)) {
    throw std::runtime_error(fmt::format(
        "--units si: the drive of {} ran a plant with T_theta = {:.6g} s (Theta_n / Omega_n), "
        "the plant {} has {:.6g} s: give the run's plant (--plant, --set) to convert on its "
        "bases",
        log_name, ran.T_theta, p.preset, p.T_theta));
  }
}

SiBasis si_basis(const plant_models::PlantParameters& p, const can::DecodedLog& log,
                 const std::string& log_name) {
  SiBasis b;
  b.plant = p.preset;
  b.bases = plant_models::bases_of(p);
  if (const auto ran = can::logged_parameters(log)) {
    check_same_plant(p, *ran, log_name);
    b.k_i = ran->gains.k_i;
    b.speed_set_points = firmware::is_speed_control(ran->structure);
    b.from_log = true;
  }
  b.units = sil::si_units(p, b.k_i, b.speed_set_points);
  return b;
}

// A per-unit signal in SI as the SIL writes its trace: named with its unit, the current
// reference as the current it asks for (w I_n / k_i), a set point in the controlled quantity's.
can::SiSignal si_signal(const sil::OutputUnits& u, const can::SignalSource& s,
                        can::SignalQuantity q) {
  using plant_models::Quantity;
  using plant_models::si_unit;
  const auto [per_unit, unit] = [&]() -> std::pair<double, std::string_view> {
    switch (q) {
      case can::SignalQuantity::position:
        return {u.position, si_unit(Quantity::Position)};
      case can::SignalQuantity::speed:
        return {u.speed, si_unit(Quantity::Speed)};
      case can::SignalQuantity::current_reference:
        return {u.command, si_unit(Quantity::Current)};
      case can::SignalQuantity::current:
        return {u.current, si_unit(Quantity::Current)};
      case can::SignalQuantity::set_point:
        return {u.controlled, u.controlled_unit};
      case can::SignalQuantity::none:
        break;
    }
    return {1.0, s.unit};
  }();
  return {per_unit, u.named(s.name, unit), std::string(unit)};
}

// The log's per-unit signals in SI; `conversion` holds what they then point to. A log without
// the drive's parameter set is converted on assumptions, which stderr states (--json: in its
// si_basis).
SiBasis convert_to_si(const DecodeOptions& o, const plant_models::PlantParameters& plant,
                      can::DecodedLog& log, std::optional<can::SiConversion>& conversion) {
  SiBasis b = si_basis(plant, log, o.log);
  conversion.emplace([u = b.units](const can::SignalSource& s, can::SignalQuantity q) {
    return si_signal(u, s, q);
  });
  conversion->convert(log);
  if (!b.from_log && !o.json) {
    std::cerr << fmt::format(
        "slimo decode: {}: no parameter set of the drive in the log (ParameterValue frames): "
        "--units si takes k_i = 1 and position set points\n",
        o.log);
  }
  return b;
}

int run(const DecodeOptions& o) {
  return report_errors("decode", [&] {
    check_paths(o);
    const std::optional<plant_models::PlantParameters> plant = si_plant(o);  // before the log
    const can::DbcDatabase db = can::read_dbc_files({o.dbc.begin(), o.dbc.end()});
    const can::FrameDecoder decoder = o.dbc.empty()
                                          ? can::builtin_decoder(static_cast<std::uint8_t>(o.node))
                                          : can::dbc_decoder(db);
    std::optional<can::SiConversion> conversion;  // outlives the log, which points into it
    can::DecodedLog log = can::decode_log_file(o.log, decoder);
    if (log.frames.empty() && log.rejected.total() == 0) {
      throw std::invalid_argument(fmt::format(
          "{}: holds no frame: an empty log (or blank lines only), a recording not yet begun, "
          "or the wrong file",
          o.log));
    }
    std::optional<SiBasis> si;
    if (plant) {
      si = convert_to_si(o, *plant, log, conversion);
    }
    const std::string out = formatted(o, log, si ? &*si : nullptr);
    if (o.out.empty()) {
      std::cout << out;  // checked by main, as every command's standard output
    } else {
      io::write_file(o.out, out);
    }
    if (log.complete()) {
      return kExitOk;
    }
    report_incomplete(o, log);
    return kExitDivergence;
  });
}

}  // namespace

void add_decode_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<DecodeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "decode",
      "decode every frame of a candump log: message, sender, signals with physical values and "
      "units; exit 0 when all is decoded, 1 when frames are unknown or lines rejected");
  cmd->add_option("log", o->log, "the candump log")->required();
  CLI::Option* node =
      cmd->add_option("--node", o->node, "the drive's node id, for the built-in definitions")
          ->check(CLI::Range(1, static_cast<int>(firmware::protocol::kMaxNodeId)))
          ->capture_default_str();
  cmd->add_option("--dbc", o->dbc,
                  "decode by this DBC file instead of the built-in definitions; repeat it for "
                  "several (a SIL log: slimo.dbc and sil_bridge.dbc)")
      ->excludes(node);
  CLI::Option* csv =
      cmd->add_flag("--csv", o->csv,
                    "one CSV row per signal: time_s,interface,id,message,sender,signal,value,unit");
  cmd->add_flag("--json", o->json, "one JSON object: frames, counts, rejected_lines")
      ->excludes(csv);
  cmd->add_option("--out", o->out, "write the output to this file instead of standard output");
  cmd->add_option("--units", o->units,
                  "pu (per-unit, as on the wire; the default) or si: the per-unit signals in SI "
                  "on the plant's bases, each named with its unit (position_rad, speed_rad_s, "
                  "current_reference_A: the current it asks for; docs/units.md)")
      ->check(units_check())
      ->capture_default_str();
  add_plant_flags(*cmd, o->plant, *design_defaults().plant, o->set);
  cmd->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace slimo::cli
