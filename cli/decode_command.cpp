#include "cli/decode_command.hpp"
#include "cli/command_errors.hpp"

#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "can/log_decoder.hpp"
#include "firmware/protocol/protocol_definition.hpp"
#include "io/output_file.hpp"
#include "io/output_paths.hpp"

namespace slimo::cli {

namespace {

struct DecodeOptions {
  std::string log;
  std::vector<std::string> dbc;
  int node = 1;
  bool csv = false;
  bool json = false;
  std::string out;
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

std::string json_text(const can::DecodedLog& log) {
  nlohmann::json frames = nlohmann::json::array();
  for (const auto& f : log.frames) {
    frames.push_back(frame_json(f));
  }
  nlohmann::json listed = nlohmann::json::array();
  for (const auto& r : log.first_rejected) {
    listed.push_back(
        {{"line", r.line}, {"reason", can::describe(r.error.reason)}, {"detail", r.error.detail}});
  }
  const nlohmann::json j{
      {"frames", frames}, {"counts", counts_json(log)}, {"rejected_lines", listed}};
  // A log's interface names and a DBC's units are bytes, not always UTF-8: replaced, never fatal.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string formatted(const DecodeOptions& o, const can::DecodedLog& log) {
  if (o.json) {
    return json_text(log);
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

// The output is complete all the same; stderr says what it lacks: the rejected lines (the first
// few; --json lists them in its output) and one line of counts.
void report_incomplete(const DecodeOptions& o, const can::DecodedLog& log) {
  if (!o.json) {
    for (const auto& r : log.first_rejected) {
      std::cerr << "slimo decode: " << can::CandumpError(o.log, r.line, r.error).what() << "\n";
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

int run(const DecodeOptions& o) {
  return report_errors("decode", [&] {
    check_paths(o);
    const can::DbcDatabase db = can::read_dbc_files({o.dbc.begin(), o.dbc.end()});
    const can::FrameDecoder decoder = o.dbc.empty()
                                          ? can::builtin_decoder(static_cast<std::uint8_t>(o.node))
                                          : can::dbc_decoder(db);
    const can::DecodedLog log = can::decode_log_file(o.log, decoder);
    const std::string out = formatted(o, log);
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
  cmd->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace slimo::cli
