#include "cli/replay_command.hpp"
#include "cli/command_errors.hpp"
#include "cli/numbers.hpp"

#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "can/bus_factory.hpp"
#include "can/replay.hpp"
#include "firmware/protocol/protocol_definition.hpp"
#include "parameters/firmware_parameters.hpp"

namespace slimo::cli {

namespace {

struct ReplayOptions {
  std::string log;
  std::string bus = can::kInprocBus;
  bool check = false;
  std::string params;
  int node = 1;
  int dac_bits = 12;
  double dac_full_scale = 1.25;
  double speed = 1.0;
  int loops = 1;
  std::vector<std::string> map;
  std::optional<double> skip_gaps;
  bool json = false;
};

firmware::ParameterSet parameters_for(const ReplayOptions& o, const can::CandumpLog& log) {
  if (!o.params.empty()) {
    return parameters::to_valid_firmware(parameters::read_parameter_file(o.params), o.params);
  }
  const auto recorded = can::recorded_parameters(log, static_cast<std::uint8_t>(o.node));
  if (!recorded) {
    throw std::runtime_error(fmt::format(
        "{} does not begin with node {}'s parameter set (ParameterValue frames): give --params",
        o.log, o.node));
  }
  return *recorded;
}

// The check, a bad log refused as "LOG:LINE: why" (exit 2).
can::ReplayCheck checked(const ReplayOptions& o, const can::CandumpLog& log) {
  try {
    return can::check_replay(log, parameters_for(o, log),
                             {static_cast<std::uint8_t>(o.node), o.dac_bits, o.dac_full_scale});
  } catch (const can::BadReplayLog& e) {
    throw std::runtime_error(e.line() > 0 ? fmt::format("{}:{}: {}", o.log, e.line(), e.what())
                                          : fmt::format("{}: {}", o.log, e.what()));
  }
}

nlohmann::json check_json(const can::ReplayCheck& r) {
  nlohmann::json j{
      {"ok", r.ok()}, {"input_frames", r.input_frames}, {"compared_frames", r.compared_frames}};
  if (r.divergence) {
    j["divergence"] = {{"frame", r.divergence->frame},
                       {"line", r.divergence->line},
                       {"time_s", static_cast<double>(r.divergence->time_us) * 1e-6},
                       {"expected", r.divergence->expected},
                       {"actual", r.divergence->actual}};
  }
  if (r.ended_early) {
    j["ended_early"] = {
        {"line", r.ended_early->line},
        {"time_s", static_cast<double>(r.ended_early->time_us) * 1e-6},
        {"actual", r.ended_early->actual.empty() ? nlohmann::json(nullptr)
                                                 : nlohmann::json(r.ended_early->actual)}};
  }
  return j;
}

std::string check_text(const ReplayOptions& o, const can::ReplayCheck& r) {
  if (r.ok()) {
    return fmt::format(
        "slimo replay: {}: the firmware reproduces the log: {} controller frames match ({} "
        "frames fed)\n",
        o.log, r.compared_frames, r.input_frames);
  }
  if (const auto& e = r.ended_early) {
    const std::string what =
        e->actual.empty()
            ? "its last line is cut (the recorder was stopped while it wrote)"
            : fmt::format(
                  "the firmware answers its last frames with\n  {}\n  which the log does "
                  "not hold (the recording was cut short, by SIGINT say)",
                  e->actual);
    return fmt::format(
        "slimo replay: {}: the log ends early at t = {:.6f} s, line {}: {}; the {} controller "
        "frames it holds match: record the run again to check all of it\n",
        o.log, static_cast<double>(e->time_us) * 1e-6, e->line, what, r.compared_frames);
  }
  const auto& d = *r.divergence;
  return fmt::format(
      "slimo replay: {}: first divergence at t = {:.6f} s, log line {}:\n  expected {}\n  "
      "actual   {}\n  ({} controller frames matched before)\n",
      o.log, static_cast<double>(d.time_us) * 1e-6, d.line, d.expected, d.actual,
      r.compared_frames);
}

int check(const ReplayOptions& o, const can::CandumpLog& log) {
  if (const auto e = parameters::dac_settings_error(o.dac_bits, o.dac_full_scale, "--dac-bits",
                                                    "--dac-full-scale")) {
    throw std::runtime_error(*e);
  }
  const can::ReplayCheck r = checked(o, log);
  std::cout << (o.json ? check_json(r).dump(2) + "\n" : check_text(o, r));
  return r.ok() ? kExitOk : kExitDivergence;
}

can::ReplayTiming timing_of(const ReplayOptions& o) {
  if (!(o.speed > 0.0) || o.loops < 1) {
    throw std::runtime_error("--speed must be > 0 and --loop >= 1");
  }
  can::ReplayTiming t;
  t.speed = o.speed;
  t.loops = o.loops;
  t.skip_gaps_s = o.skip_gaps;
  for (const auto& m : o.map) {
    const auto eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) {
      throw std::runtime_error(fmt::format("--map '{}': write TO=FROM, e.g. vcan0=can0", m));
    }
    t.mapping.emplace_back(m.substr(0, eq), m.substr(eq + 1));
  }
  return t;
}

int run(const ReplayOptions& o) {
  return report_errors("replay", [&] {
    if (o.check) {  // a log cut while it was written is checked up to its cut
      return check(o, can::read_candump_file(o.log, can::Strictness::strict_cut_end));
    }
    const can::CandumpLog log = can::read_candump_file(o.log);
    const auto bus = can::open_bus(o.bus);
    const std::size_t sent = can::play_replay(log, *bus, timing_of(o));
    std::cerr << fmt::format("slimo replay: {} frames sent to {}\n", sent, o.bus);
    return 0;
  });
}

}  // namespace

void add_replay_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "play a candump log with its timing, or --check it against this firmware");
  cmd->add_option("log", o->log, "the candump log")->required();
  cmd->add_option("--bus", o->bus, "where to play it: inproc")->capture_default_str();
  cmd->add_flag("--check", o->check,
                "feed the recorded plant and host frames to the firmware in lockstep and compare "
                "its frames with the recorded ones: exit 0 when they match, 1 at the first "
                "divergence or when the log ends early (a recording cut short), 2 for a log "
                "that cannot be checked (unreadable, times going back, no run in it)");
  cmd->add_option("--params", o->params,
                  "the parameter set (TOML) for --check; default: the log's preamble");
  cmd->add_option("--node", o->node, "the controller's node id")
      ->check(CLI::Range(1, static_cast<int>(firmware::protocol::kMaxNodeId)))
      ->capture_default_str();
  cmd->add_option("--dac-bits", o->dac_bits, "--check: the board's DAC bits")
      ->capture_default_str();
  cmd->add_option("--dac-full-scale", o->dac_full_scale, "--check: w_1 at the largest DAC code")
      ->check(finite_number_check())
      ->capture_default_str();
  cmd->add_option("--speed", o->speed, "play faster (> 1) or slower")
      ->check(finite_number_check())
      ->capture_default_str();
  cmd->add_option("--loop", o->loops, "play the log this many times")->capture_default_str();
  cmd->add_option("--map", o->map, "TO=FROM: play FROM's frames as TO (canplayer's assignment)");
  cmd->add_option("--skip-gaps", o->skip_gaps, "skip gaps longer than this many seconds")
      ->check(finite_number_check());
  cmd->add_flag("--json", o->json, "--check: print the result as one JSON object");
  cmd->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace slimo::cli
