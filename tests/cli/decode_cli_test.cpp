// `slimo decode` through the real binary: a log recorded by `slimo sil --candump` decoded as
// text, CSV (checked against python-can and canmatrix) and JSON; the generated DBCs decoding
// it as the built-in definitions do; unknown frames and rejected lines counted (exit 1);
// bad input refused (exit 2).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "can/candump_log.hpp"
#include "tests/support/run_slimo.hpp"
#include "tests/support/source_paths.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;
using testing::slurp;

using testing::kProtocolDir;
const std::string kGeneratedDbcs =
    fmt::format("--dbc {} --dbc {}", (kProtocolDir / "slimo.dbc").string(),
                (kProtocolDir / "sil_bridge.dbc").string());

fs::path output(const std::string& name) {
  return fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
}

// A log of the bench's first 50 ms: the parameter preamble, the run, telemetry (ctest runs
// the tests in parallel: each records its own).
fs::path recorded(const std::string& name) {
  const fs::path log = output(name);
  const auto r =
      run_slimo("sil --duration 0.05 --json --run-id 0x5A3C91E7 --candump " + log.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return log;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

bool has_line(const std::vector<std::string>& lines, const std::string& line) {
  return std::ranges::find(lines, line) != lines.end();
}

TEST(DecodeCli, TextIsOneLinePerFrameWithNamesSendersValuesAndUnits) {
  const fs::path log = recorded("decode_text.log");
  const auto r = run_slimo("decode " + log.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto lines = lines_of(r.out);
  EXPECT_EQ(lines.size(), can::read_candump_file(log).frames.size());
  EXPECT_EQ(lines.front(), "0.000000  can0  0x036  SilOpen  Plant  run_id=1513918951  attempt=0");
  EXPECT_TRUE(has_line(lines, "0.000000  can0  0x020  DriveCommand  Host  action=1 (Enable)"));
  EXPECT_TRUE(has_line(lines, "0.000000  can0  0x022  PositionSetpoint  Host  setpoint=25 p.u."));
  EXPECT_TRUE(has_line(lines,
                       "0.002500  can0  0x030  SilSample  Plant  sequence=2  motor_counts=1  "
                       "load_counts=1  run_tag=231"));
  EXPECT_TRUE(has_line(lines,
                       "0.000000  can0  0x021  Heartbeat  Drive  state=2 (Running)  fault=0 "
                       "(None)  speed_limited=1  current_limited=1  bridge_enabled=1  "
                       "parameters_unlocked=0  rejected_frames=0  rejected_reasons=0"));
  // The rigid drive's Telemetry speed is the motor's, as measured (the observer's 0.006 after
  // the first step; it was the unused n_L, always 0).
  EXPECT_TRUE(has_line(lines,
                       "0.002500  can0  0x023  Telemetry  Drive  position=0.000694 p.u.  "
                       "speed=0.006 p.u.  current_reference=1 p.u."));
}

// The CSV's rows as their fields (no field of this log is quoted).
std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : lines_of(text)) {
    std::vector<std::string> fields(1);
    for (const char c : line) {
      if (c == ',') {
        fields.emplace_back();
      } else {
        fields.back().push_back(c);
      }
    }
    rows.push_back(fields);
  }
  return rows;
}

TEST(DecodeCli, CsvIsOneRowPerSignalAndHoldsWhatCanmatrixDecodes) {
  const fs::path log = recorded("decode_csv.log");
  const fs::path csv = output("decode_csv.csv");
  const auto r = run_slimo("decode " + log.string() + " --csv --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "--out: nothing on stdout";
  EXPECT_EQ(slurp(csv), run_slimo("decode --csv " + log.string()).out);
  const auto rows = csv_rows(slurp(csv));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front(), (std::vector<std::string>{"time_s", "interface", "id", "message",
                                                    "sender", "signal", "value", "unit"}));
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 8U) << fmt::format("{}", fmt::join(row, ","));
  }
  EXPECT_TRUE(
      has_line(lines_of(slurp(csv)), "0.002500,can0,0x023,Telemetry,Drive,position,0.000694,p.u."));
  EXPECT_TRUE(has_line(lines_of(slurp(csv)), "0.000000,can0,0x020,DriveCommand,Host,action,1,"));
  // Other people's tools: python-can reads the log, canmatrix decodes it through the DBCs, and
  // every row must hold the frame, the names and the value they give.
  const auto compared = [&](const fs::path& table) {
    return testing::run_command(fmt::format(
        "/usr/bin/python3 {}/tests/can/decode_log_with_dbc.py {} {} --compare-csv {}",
        SLIMO_SOURCE_DIR, (kProtocolDir / "slimo.dbc").string(), log.string(), table.string()));
  };
  const auto agreed = compared(csv);
  EXPECT_EQ(agreed.status, 0) << agreed.out << agreed.err;
  EXPECT_NE(agreed.out.find("0 disagreements with canmatrix"), std::string::npos) << agreed.out;
  // and the check can fail: one value changed
  std::string changed = slurp(csv);
  changed.replace(changed.find(",position,0.000694,"), 19, ",position,0.000695,");
  std::ofstream(output("decode_csv_changed.csv")) << changed;
  const auto differs = compared(output("decode_csv_changed.csv"));
  EXPECT_EQ(differs.status, 1) << differs.out;
}

TEST(DecodeCli, TheDecodeScriptOfOtherPeoplesToolsHasAHelp) {
  const auto r = testing::run_command(
      fmt::format("/usr/bin/python3 {}/tests/can/decode_log_with_dbc.py --help", SLIMO_SOURCE_DIR));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("usage: decode_log_with_dbc.py DBC [DBC ...] LOG"), std::string::npos)
      << r.out;
}

TEST(DecodeCli, JsonHoldsEveryFrameAndTheCounts) {
  const fs::path log = recorded("decode_json.log");
  const auto r = run_slimo("decode " + log.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  const std::size_t frames = can::read_candump_file(log).frames.size();
  ASSERT_EQ(j.at("frames").size(), frames);
  const auto& counts = j.at("counts");
  EXPECT_EQ(counts.at("lines"), frames);
  EXPECT_EQ(counts.at("frames"), frames);
  EXPECT_EQ(counts.at("decoded"), frames);
  EXPECT_EQ(counts.at("unknown"), 0);
  EXPECT_EQ(counts.at("rejected").size(), can::kRejectionKinds);
  EXPECT_EQ(counts.at("rejected").at("bad data"), 0);
  EXPECT_TRUE(j.at("rejected_lines").empty());
  const auto telemetry = std::ranges::find_if(j.at("frames"), [](const auto& f) {
    return f.at("message") == "Telemetry" && f.at("time_s") == 0.0025;
  });
  ASSERT_NE(telemetry, j.at("frames").end());
  EXPECT_EQ(telemetry->at("id"), "0x023");
  EXPECT_EQ(telemetry->at("interface"), "can0");
  EXPECT_EQ(telemetry->at("sender"), "Drive");
  EXPECT_EQ(telemetry->at("signals").at("position").at("value"), 0.000694);
  EXPECT_EQ(telemetry->at("signals").at("position").at("unit"), "p.u.");
  const auto& heartbeat = *std::ranges::find_if(
      j.at("frames"), [](const auto& f) { return f.at("message") == "Heartbeat"; });
  EXPECT_EQ(heartbeat.at("signals").at("state").at("value"), 2);
  EXPECT_EQ(heartbeat.at("signals").at("state").at("label"), "Running");
  EXPECT_FALSE(heartbeat.at("signals").at("rejected_frames").contains("label"));
}

TEST(DecodeCli, TheGeneratedDbcsDecodeTheLogAsTheBuiltInDefinitions) {
  const fs::path log = recorded("decode_dbc.log");
  for (const std::string format : {"", "--csv", "--json"}) {
    const auto builtin = run_slimo(fmt::format("decode {} {}", log.string(), format));
    const auto dbc =
        run_slimo(fmt::format("decode {} {} {}", log.string(), format, kGeneratedDbcs));
    ASSERT_EQ(builtin.status, 0) << builtin.err;
    ASSERT_EQ(dbc.status, 0) << dbc.err;
    EXPECT_EQ(dbc.out, builtin.out) << format;
  }
  // slimo.dbc alone lacks the SIL bridge's frames: they are unknown, and said so
  const auto drive_only = run_slimo(
      fmt::format("decode {} --dbc {}", log.string(), (kProtocolDir / "slimo.dbc").string()));
  EXPECT_EQ(drive_only.status, 1);
  EXPECT_NE(drive_only.out.find("0x030  unknown: no message of the DBC files has this id  data="),
            std::string::npos);
}

// --units si, checked against bases the test computes itself (docs/units.md): the thesis
// bench's I_n = 20 A, Omega_n = 1900 rpm, Theta_n = 0.2 turn, or the Maxon preset's.
struct Bases {
  double position_rad, speed_rad_s, current_A;
};
constexpr double kTwoPi = 6.283185307179586;
constexpr Bases kBench{0.2 * kTwoPi, 1900.0 * kTwoPi / 60.0, 20.0};

// Every per-unit signal of the protocol and what it is one per-unit of, written out here and
// not taken from the definitions, so that a wrong `quantity` in them fails: {base, SI unit}.
std::pair<double, std::string> si_of(const std::string& signal, const Bases& b, double k_i,
                                     bool speed_set_points) {
  const std::pair set_point = speed_set_points ? std::pair{b.speed_rad_s, std::string("rad/s")}
                                               : std::pair{b.position_rad, std::string("rad")};
  const std::map<std::string, std::pair<double, std::string>> table{
      {"position", {b.position_rad, "rad"}},
      {"speed", {b.speed_rad_s, "rad/s"}},
      {"motor_speed", {b.speed_rad_s, "rad/s"}},
      {"load_speed", {b.speed_rad_s, "rad/s"}},
      {"current_reference", {b.current_A / k_i, "A"}},  // the current w_1 asks for
      {"measured_current", {b.current_A, "A"}},
      {"mean_current", {b.current_A, "A"}},
      {"speed_limiter_input", {b.current_A / k_i, "A"}},
      {"speed_limiter_output", {b.current_A / k_i, "A"}},
      {"current_limiter_input", {b.current_A / k_i, "A"}},
      {"setpoint", set_point},
      {"error", set_point},
      {"reference", set_point},
      {"integrator", set_point},
      {"correction", set_point},
  };
  return table.at(signal);
}

std::string si_name(const std::string& signal, std::string unit) {
  std::ranges::replace(unit, '/', '_');
  return signal + "_" + unit;
}

// The SI decode of `log` is its per-unit decode, signal by signal, times the bases; the other
// signals are as they were. Returns how many signals were converted.
std::size_t expect_si_decode(const fs::path& log, const std::string& flags, const Bases& b,
                             double k_i, bool speed_set_points) {
  const auto pu = run_slimo("decode --json " + log.string());
  const auto si = run_slimo("decode --json --units si " + flags + " " + log.string());
  EXPECT_EQ(pu.status, 0) << pu.err;
  EXPECT_EQ(si.status, 0) << si.err;
  EXPECT_TRUE(si.err.empty()) << si.err;
  const auto p = pu.json();
  const auto s = si.json();
  EXPECT_EQ(s.at("units"), "si");
  EXPECT_EQ(s.at("si_basis").at("drive_parameters"), "log");
  EXPECT_EQ(s.at("si_basis").at("k_i"), k_i);
  EXPECT_EQ(s.at("si_basis").at("set_points"), speed_set_points ? "speed" : "position");
  EXPECT_EQ(s.at("frames").size(), p.at("frames").size());
  std::size_t converted = 0;
  for (std::size_t k = 0; k < p.at("frames").size(); ++k) {
    const auto& pu_signals = p.at("frames").at(k).at("signals");
    const auto& si_signals = s.at("frames").at(k).at("signals");
    EXPECT_EQ(si_signals.size(), pu_signals.size());
    for (const auto& [name, v] : pu_signals.items()) {
      if (v.at("unit") != "p.u.") {
        EXPECT_EQ(si_signals.at(name), v) << name << " is not per-unit: as it was";
        continue;
      }
      const auto [base, unit] = si_of(name, b, k_i, speed_set_points);
      const auto& c = si_signals.at(si_name(name, unit));
      EXPECT_EQ(c.at("unit"), unit) << name;
      EXPECT_DOUBLE_EQ(c.at("value").get<double>(), v.at("value").get<double>() * base) << name;
      ++converted;
    }
  }
  return converted;
}

TEST(DecodeCli, UnitsSiIsThePerUnitDecodeTimesThePlantsBases) {
  const fs::path log = recorded("decode_si.log");
  EXPECT_GT(expect_si_decode(log, "", kBench, 1.0, false), 200U);
  // The drive's k_i comes from the log's parameter set: w_1 = 0.5 is the current 0.5 / k_i.
  const fs::path k_i = output("decode_si_k_i.log");
  ASSERT_EQ(
      run_slimo("sil --duration 0.03 --json --gains k_i=0.5 --candump " + k_i.string()).status, 0);
  EXPECT_GT(expect_si_decode(k_i, "", kBench, 0.5, false), 100U);
  // The speed structure's set points, errors and references are speeds.
  const fs::path speed = output("decode_si_speed.log");
  ASSERT_EQ(
      run_slimo("sil --duration 0.03 --json --structure speed --candump " + speed.string()).status,
      0);
  EXPECT_GT(expect_si_decode(speed, "", kBench, 1.0, true), 100U);
  // Another plant's bases: the Maxon preset (5.87 A, 2740 rpm, 1 turn).
  const fs::path maxon = output("decode_si_maxon.log");
  ASSERT_EQ(
      run_slimo("sil --duration 0.03 --json --plant maxon-f2260-881 --candump " + maxon.string())
          .status,
      0);
  EXPECT_GT(expect_si_decode(maxon, "--plant maxon-f2260-881",
                             {kTwoPi, 2740.0 * kTwoPi / 60.0, 5.87}, 1.0, false),
            100U);
  // --set changes the bases as it does for slimo sil
  EXPECT_GT(expect_si_decode(log, "--set I_n=10", {kBench.position_rad, kBench.speed_rad_s, 10.0},
                             1.0, false),
            200U);
}

TEST(DecodeCli, UnitsSiNamesEachSignalWithItsUnitInTextAndCsvAndByTheDbcsAlike) {
  const fs::path log = recorded("decode_si_text.log");
  const auto text = run_slimo("decode --units si " + log.string());
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_TRUE(has_line(lines_of(text.out),
                       "0.000000  can0  0x022  PositionSetpoint  Host  "
                       "setpoint_rad=31.41592653589793 rad"));
  EXPECT_TRUE(has_line(lines_of(text.out),
                       "0.002500  can0  0x023  Telemetry  Drive  "
                       "position_rad=0.0008721061206365265 rad  speed_rad_s=1.1938052083641215 "
                       "rad/s  current_reference_A=20 A"));
  EXPECT_TRUE(has_line(lines_of(text.out),
                       "0.002500  can0  0x030  SilSample  Plant  sequence=2  motor_counts=1  "
                       "load_counts=1  run_tag=231"))
      << "counters stay as they are";
  const auto csv = run_slimo("decode --csv --units si " + log.string());
  EXPECT_TRUE(
      has_line(lines_of(csv.out), "0.002500,can0,0x023,Telemetry,Drive,current_reference_A,20,A"));
  for (const std::string format : {"", "--csv", "--json"}) {
    const auto dbc =
        run_slimo(fmt::format("decode --units si {} {} {}", log.string(), format, kGeneratedDbcs));
    EXPECT_EQ(dbc.out, run_slimo(fmt::format("decode --units si {} {}", log.string(), format)).out)
        << format;
  }
  // --units pu is the default, byte for byte
  for (const std::string format : {"", "--csv", "--json"}) {
    EXPECT_EQ(run_slimo(fmt::format("decode --units pu {} {}", log.string(), format)).out,
              run_slimo(fmt::format("decode {} {}", log.string(), format)).out);
  }
  // docs/units.md names every signal decode converts, with its unit
  const std::string units_page = slurp(fs::path(SLIMO_SOURCE_DIR) / "docs" / "units.md");
  // The decoded object outlives the loop (a range over a temporary's member would not).
  const auto decoded = run_slimo("decode --json --units si " + log.string()).json();
  for (const auto& frame : decoded.at("frames")) {
    for (const auto& [name, v] : frame.at("signals").items()) {
      if (v.at("unit") == "rad" || v.at("unit") == "rad/s" || v.at("unit") == "A") {
        EXPECT_NE(units_page.find("`" + name + "`"), std::string::npos) << name;
      }
    }
  }
}

// A log without the drive's parameter set (a bench recording started after the preamble):
// k_i = 1 and position set points, said on stderr and in the JSON.
TEST(DecodeCli, UnitsSiWithoutTheDrivesParameterSetSaysWhatItAssumes) {
  const fs::path full = recorded("decode_si_no_set.log.sil");
  const fs::path log = output("decode_si_no_set.log");
  std::ofstream out(log);
  for (const auto& line : lines_of(slurp(full))) {
    if (line.find(" can0 029#") == std::string::npos) {  // no ParameterValue
      out << line << "\n";
    }
  }
  out.close();
  const auto text = run_slimo("decode --units si " + log.string());
  EXPECT_EQ(text.status, 0);
  EXPECT_EQ(text.err, "slimo decode: " + log.string() +
                          ": no parameter set of the drive in the log (ParameterValue frames): "
                          "--units si takes k_i = 1 and position set points\n");
  const auto json = run_slimo("decode --json --units si " + log.string());
  EXPECT_TRUE(json.err.empty()) << json.err;
  EXPECT_EQ(json.json().at("si_basis").at("drive_parameters"), "assumed");
  // a set whose CRC does not check is none either
  std::string corrupted = slurp(full);
  const std::size_t word = corrupted.find(" can0 029#05") + 12;
  corrupted[word] = corrupted[word] == '0' ? '1' : '0';
  std::ofstream(log) << corrupted;
  EXPECT_EQ(run_slimo("decode --json --units si " + log.string())
                .json()
                .at("si_basis")
                .at("drive_parameters"),
            "assumed");
}

// A SIL log's first lines, then a frame of another node (node 5's heartbeat), a line the
// reader rejects, a frame of the wrong length and one whose value is outside its range.
fs::path flawed_log(const std::string& name) {
  const fs::path log = output(name);
  std::ifstream in(recorded(name + ".sil"));
  std::ofstream out(log);
  std::string line;
  for (int k = 0; k < 3 && std::getline(in, line); ++k) {
    out << line << "\n";
  }
  out << "(0000000000.001000) can0 0A1#020000000000\n"
         "(0000000000.001000) can0 023#01020Z\n"
         "(0000000000.002000) can0 023#010203\n"
         "(0000000000.002000) can0 020#09\n";
  return log;
}

// The JSON is written a frame at a time (a long log never holds the tree of all its frames),
// yet it is what one dump(2) of the whole object writes, to the byte: for a clean log, a log
// with unknown frames and rejected lines, an SI decode, and a log of no decodable frame.
TEST(DecodeCli, JsonWrittenFrameByFrameIsTheWholeObjectsDump) {
  const std::string clean = recorded("decode_stream.log").string();
  const std::string flawed = flawed_log("decode_stream_flawed.log").string();
  const fs::path garbage = output("decode_stream_garbage.log");
  std::ofstream(garbage) << "not a frame\n";
  for (const std::string& args :
       {clean, clean + " --units si", flawed, flawed + " --units si", garbage.string()}) {
    const auto r = run_slimo("decode " + args + " --json");
    ASSERT_FALSE(r.out.empty()) << args << "\n" << r.err;
    EXPECT_EQ(r.out, nlohmann::json::parse(r.out).dump(2) + "\n") << args;
  }
}

TEST(DecodeCli, UnknownFramesAndRejectedLinesAreCountedAndExit1) {
  const fs::path log = flawed_log("decode_flawed.log");
  for (const std::string& definitions : {std::string(), kGeneratedDbcs}) {
    const auto r = run_slimo(fmt::format("decode {} --json {}", log.string(), definitions));
    EXPECT_EQ(r.status, 1) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j.at("frames").size(), 6U) << "every frame, the unknown ones too";
    EXPECT_EQ(j.at("counts").at("lines"), 7);
    EXPECT_EQ(j.at("counts").at("decoded"), 3);
    EXPECT_EQ(j.at("counts").at("unknown"), 3);
    EXPECT_EQ(j.at("counts").at("rejected").at("bad data"), 1);
    EXPECT_EQ(j.at("rejected_lines").at(0).at("line"), 5);
    const auto& foreign = j.at("frames").at(3);
    EXPECT_TRUE(foreign.at("message").is_null());
    EXPECT_EQ(foreign.at("data"), "020000000000");
    EXPECT_TRUE(foreign.at("signals").empty());
  }
  const auto text = run_slimo("decode " + log.string());
  EXPECT_EQ(text.status, 1);
  EXPECT_EQ(lines_of(text.out).size(), 6U);
  EXPECT_TRUE(has_line(lines_of(text.out),
                       "0.001000  can0  0x0A1  unknown: the id of node 5, not of node 1 (--node)  "
                       "data=020000000000"));
  EXPECT_TRUE(
      has_line(lines_of(text.out),
               "0.002000  can0  0x023  unknown: 3 data bytes, Telemetry has 8  data=010203"));
  EXPECT_EQ(text.err, fmt::format("slimo decode: {0}:5: bad data: expected hex byte pairs, got "
                                  "'01020Z'\nslimo decode: {0}: not every frame decoded: 3 of 6 "
                                  "frames unknown, 1 of 7 lines rejected (1 bad data)\n",
                                  log.string()));
  // --node names the drive: node 5's frame decodes, node 1's are then another node's
  const auto node5 = run_slimo("decode " + log.string() + " --node 5 --json");
  EXPECT_EQ(node5.json().at("frames").at(3).at("message"), "Heartbeat") << node5.out;
}

TEST(DecodeCli, AFewRejectedLinesAreListedThenCounted) {
  const fs::path log = output("decode_garbage.log");
  std::ofstream out(log);
  for (int k = 0; k < 25; ++k) {
    out << "garbage " << k << "\n";
  }
  out.close();
  const auto r = run_slimo("decode " + log.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty());
  const auto err = lines_of(r.err);
  ASSERT_EQ(err.size(), 12U) << r.err;
  EXPECT_EQ(err[0].rfind("slimo decode: " + log.string() + ":1: bad timestamp", 0), 0U) << err[0];
  EXPECT_EQ(err[10], "slimo decode: " + log.string() + ": 15 more rejected lines not listed");
  EXPECT_NE(err[11].find("0 of 0 frames unknown, 25 of 25 lines rejected (25 bad timestamp)"),
            std::string::npos)
      << err[11];
}

void expect_refused(const testing::CommandRun& r, const std::string& says) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.rfind("slimo decode: error: ", 0), 0U) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(DecodeCli, BadInputIsRefusedWithExit2) {
  const fs::path log = recorded("decode_refusals.log");
  const fs::path missing = output("decode_no_such.log");
  expect_refused(run_slimo("decode " + missing.string()), missing.string() + ": no such file");
  expect_refused(run_slimo("decode " + output("").string()), "is a folder, not a file");
  const fs::path bad_dbc = output("decode_bad.dbc");
  std::ofstream(bad_dbc) << "BO_ 32 M: 1 Host\n SG_ a : 0|8@0+ (1,0) [0|0] \"\" X\n";
  expect_refused(run_slimo(fmt::format("decode {} --dbc {}", log.string(), bad_dbc.string())),
                 bad_dbc.string() + ":2: a: big-endian (@0) signals are not supported");
  expect_refused(run_slimo(fmt::format("decode {} --dbc {}", log.string(), log.string())),
                 log.string() + ":1: unknown statement '(0000000000.000000)'");
  expect_refused(run_slimo("decode " + log.string() + " --csv --node 1 --json-x"), "--json-x");
  const auto both = run_slimo("decode " + log.string() + " --csv --json");
  EXPECT_EQ(both.status, 2);  // --json on the line: the failure is reported as JSON
  EXPECT_EQ(nlohmann::json::parse(both.err).at("message"), "--csv excludes --json") << both.err;
  expect_refused(run_slimo("decode " + log.string() + " --node 2 " + kGeneratedDbcs),
                 "--node excludes --dbc");
  expect_refused(run_slimo("decode " + log.string() + " --node 64"), "--node");
  expect_refused(run_slimo("decode " + log.string() + " --out " + log.string()),
                 "the log and --out name one file");
  expect_refused(run_slimo("decode " + log.string() + " --out /nonexistent/x.txt"),
                 "cannot write /nonexistent/x.txt");
  EXPECT_EQ(can::read_candump_file(log).rejections.total(), 0U) << "the log is left as it was";
}

TEST(DecodeCli, UnitsSiNeedsAMotorPlantAndTheRunsPlant) {
  const fs::path log = recorded("decode_si_refused.log");
  const fs::path plant = output("decode_si_state_space.toml");
  std::ofstream(plant) << "[state_space]\nstates = [\"x1\", \"x2\"]\n"
                          "A = [[0, 1], [0, -1]]\nb = [0, 1]\nc = [1, 0]\n";
  expect_refused(
      run_slimo(fmt::format("decode {} --units si --plant {}", log.string(), plant.string())),
      "is a state-space plant, which has no nominal values");
  expect_refused(run_slimo("decode " + log.string() + " --units si --plant maxon-f2260-881"),
                 "ran a plant with T_theta = 0.006316 s (Theta_n / Omega_n), the plant "
                 "maxon-f2260-881 has 0.0218978 s");
  expect_refused(run_slimo("decode " + log.string() + " --plant two-mass"),
                 "--plant and --set give the bases of --units si");
  expect_refused(run_slimo("decode " + log.string() + " --units SI"), "the units are pu");
  expect_refused(run_slimo("decode " + log.string() + " --units si --set I_n=-1"), "I_n");
  expect_refused(run_slimo("decode " + log.string() + " --units si --plant nope"),
                 "unknown plant 'nope'");
}

// What a hostile user may hand decode: each refused or counted with its reason, never a crash,
// a silent exit 0 or a terminal driven by the log's bytes.
TEST(DecodeCli, AnEmptyLogIsRefusedNotDecodedToNothing) {
  const fs::path log = output("decode_empty.log");
  std::ofstream(log) << "\n\n";
  expect_refused(run_slimo("decode " + log.string()), log.string() + ": holds no frame");
}

TEST(DecodeCli, ControlBytesOfARejectedLineAreEscapedOnStderr) {
  const fs::path log = output("decode_escape.log");
  std::ofstream(log) << "\x1b]0;title\x07 \x01\n";
  const auto r = run_slimo("decode " + log.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'\\x1B]0;title\\x07'"), std::string::npos) << r.err;
}

TEST(DecodeCli, AnOutputItCannotWriteIsExit2) {
  const fs::path log = recorded("decode_full.log");
  for (const char* output : {"> /dev/full", ">&-"}) {
    const auto r = testing::run_command(
        fmt::format("sh -c '{} decode {} --csv {}'", SLIMO_BINARY, log.string(), output));
    EXPECT_EQ(r.status, 2) << output;
    EXPECT_EQ(r.err,
              "slimo decode: error: cannot write the output to standard output (a full disk?)\n")
        << output;
  }
  expect_refused(run_slimo("decode " + log.string() + " --out /dev/full"),
                 "cannot write /dev/full");
}

}  // namespace
}  // namespace slimo
