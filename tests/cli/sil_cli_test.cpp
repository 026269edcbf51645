// The command-line contract of `slimo sil`: outputs, scenarios and their errors.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;

fs::path write(const std::string& name, const std::string& body) {
  fs::path path = fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
  std::ofstream(path) << body;
  return path;
}

TEST(SilCli, BenchByDefaultWithEveryMetric) {
  const auto r = run_slimo("sil --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  for (const char* key : {"rise_time_s", "overshoot_pct", "settling_time_s", "in_position_time_s",
                          "t_hg_s", "max_switching_hz", "current_limit_reversals", "peak_current",
                          "peak_speed", "final_error", "sim_seconds", "wall_seconds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_LE(j["current_limit_reversals"].get<int>(), 1);
  EXPECT_LT(j["overshoot_pct"].get<double>(), 0.5);
  EXPECT_EQ(j["structure"], "position-integrator");
}

// Every run reports its first step's time-optimal bound (design/time_optimal_bound.hpp, tested
// there against 5.85-5.88) for the simulated plant, the set's limits and the run's load, and
// the in-position time over it; a load the current cannot hold says why instead.
TEST(SilCli, EveryRunReportsItsTimeOptimalBoundAndTheRatioToIt) {
  const auto bench = run_slimo("sil --json").json();
  EXPECT_NEAR(bench["time_optimal_bound_s"].get<double>(), 0.4304, 5e-4);
  EXPECT_EQ(bench["time_optimal_bound_model"], "rigid");
  EXPECT_DOUBLE_EQ(
      bench["time_optimal_ratio"].get<double>(),
      bench["in_position_time_s"].get<double>() / bench["time_optimal_bound_s"].get<double>());
  // A resisting load, a heavier axis than designed (the bound is of the simulated one) and a
  // lower current limit each make the move longer.
  for (const char* slower : {"--torque 0.3", "--set T_m=0.33", "--i-max 0.7"}) {
    const auto j = run_slimo(std::string("sil --json ") + slower).json();
    EXPECT_GT(j["time_optimal_bound_s"].get<double>(),
              bench["time_optimal_bound_s"].get<double>() + 0.005)
        << slower;
  }
  const auto held = run_slimo("sil --json --torque 1.2 --duration 0.2");
  const auto none = held.json();
  EXPECT_TRUE(none["time_optimal_bound_s"].is_null()) << held.out;
  EXPECT_NE(none["time_optimal_bound_model"].get<std::string>().find("exceeds what the current"),
            std::string::npos)
      << none;
  EXPECT_TRUE(run_slimo("sil --json --structure speed").json()["time_optimal_bound_s"].is_null());
  const auto text = run_slimo("sil");
  EXPECT_NE(text.out.find("time-optimal bound 430."), std::string::npos) << text.out;
}

// The bench of fig. 5.34 with the braking curve instead of the six segments: in position
// (one count) within issue 20's 1.10 times the time-optimal bound (1.02-1.05 today), where the
// segments take 1.16 times it and overshoot by about 98 counts; the curve passes the set point
// by at most one count, with at most one current-limit reversal.
TEST(SilCli, TheBrakingCurveBringsTheBenchCloseToItsTimeOptimalBound) {
  const auto segments = run_slimo("sil --json").json();
  for (const char* step : {"25", "-25", "100"}) {
    const auto r = run_slimo(std::string("sil --json --speed-limit braking-curve --step ") + step);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    ASSERT_FALSE(j["time_optimal_ratio"].is_null()) << step << j;
    EXPECT_LE(j["time_optimal_ratio"].get<double>(), 1.10) << step;
    const double counts =
        j["overshoot_pct"].get<double>() / 100.0 * std::abs(std::stod(step)) * 1440;
    EXPECT_LE(counts, 1.0) << step;
    EXPECT_LE(j["current_limit_reversals"].get<int>(), 1) << step;
  }
  EXPECT_GT(segments["time_optimal_ratio"].get<double>(), 1.12);
  // The continuous regulator has no braking curve: refused, not run with another limit.
  const auto continuous = run_slimo("sil --mode continuous-ideal --speed-limit braking-curve");
  EXPECT_EQ(continuous.status, 2);
  EXPECT_NE(continuous.err.find("the braking curve is the firmware's"), std::string::npos)
      << continuous.err;
}

// The braking curve on axes that differ from its design (README, *Positioning against the
// time-optimal bound*, docs/positioning/grid.py): an inertia 20 % off and a load of 0.3 either
// way, the axis resting 0.2 s on its load before the step, stay within 1.06 times their own
// bound for steps of 25 and 100 (the segments: up to 1.6 times, thousands of counts of
// overshoot) and within a quarter count of issue 20's one count of overshoot (1.12 counts at
// most: the hold's creep, README).
TEST(SilCli, TheBrakingCurveLearnsTheInertiaAndTheLoadOfTheAxisItRuns) {
  const fs::path set = fs::path(SLIMO_TEST_OUTPUT_DIR) / "braking_curve_set.toml";
  ASSERT_EQ(run_slimo("design --speed-limit braking-curve --params-out " + set.string()).status, 0);
  struct Axis {
    double step, inertia, load;
  };
  for (const Axis& a : {Axis{25, 1.2, 0.0}, Axis{25, 0.8, 0.0}, Axis{25, 1.0, 0.3},
                        Axis{25, 1.0, -0.3}, Axis{100, 1.2, -0.3}, Axis{100, 0.8, 0.3}}) {
    const fs::path scenario = write("braking_curve_axis.toml",
                                    fmt::format("[run]\nduration = {}\n\n[[setpoint]]\nt = 0.2\n"
                                                "value = {}\n",
                                                0.8 + a.step * 6.316e-3 / 0.6, a.step));
    const auto r =
        run_slimo(fmt::format("sil --json --params {} --scenario {} --set T_m={} --torque {}",
                              set.string(), scenario.string(), 0.278 * a.inertia, a.load));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    const std::string what = fmt::format("step {}, T_m x {}, m_r {}", a.step, a.inertia, a.load);
    ASSERT_FALSE(j["time_optimal_ratio"].is_null()) << what << j;
    EXPECT_LT(j["time_optimal_ratio"].get<double>(), 1.06) << what;
    EXPECT_LE(j["overshoot_pct"].get<double>() / 100.0 * a.step * 1440, 1.25) << what;
    EXPECT_LE(j["current_limit_reversals"].get<int>(), 1) << what;
  }
}

// A set point need not lie on a count boundary: moved by (j + 1/2) / 10 of a count, the bench's
// step meets issue 20's targets (in position within 1.10 times its bound, at most one count of
// overshoot and one current-limit reversal) in at least 8 of the 10 runs (README: 17 of 20 in
// the grid's draws; each run's landing is a draw of a fraction of a count).
TEST(SilCli, TheBrakingCurveLandsSetPointsInsideACount) {
  const fs::path set = fs::path(SLIMO_TEST_OUTPUT_DIR) / "braking_curve_set.toml";
  ASSERT_EQ(run_slimo("design --speed-limit braking-curve --params-out " + set.string()).status, 0);
  int met = 0;
  for (int j = 0; j < 10; ++j) {
    const double step = 25.0 + (j + 0.5) / 10.0 / 1440.0;
    const fs::path scenario =
        write("braking_curve_inside.toml",
              fmt::format("[run]\nduration = 0.85\n\n[[setpoint]]\nt = 0\nvalue = {:.9f}\n", step));
    const auto r = run_slimo(
        fmt::format("sil --json --params {} --scenario {}", set.string(), scenario.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j_ = r.json();
    const double ratio =
        j_["time_optimal_ratio"].is_null() ? 99.0 : j_["time_optimal_ratio"].get<double>();
    const double overshoot = j_["overshoot_pct"].get<double>() / 100.0 * step * 1440;
    met += ratio <= 1.10 && overshoot <= 1.0 && j_["current_limit_reversals"].get<int>() <= 1;
  }
  EXPECT_GE(met, 8);
}

// A run longer than two seconds of wall time says how far it is on stderr (the clock is read
// once in 1024 time events, so that the report costs nothing between them); its result is
// unchanged on stdout.
TEST(SilCli, ALongRunReportsItsProgressOnStderr) {
  const auto r = run_slimo("sil --mode hybrid-pwm --duration 900 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("slimo sil: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" of 900 s simulated)"), std::string::npos) << r.err;
  EXPECT_DOUBLE_EQ(r.json()["sim_seconds"].get<double>(), 900.0);
}

TEST(SilCli, TraceAndPlot) {
  const fs::path trace = fs::path(SLIMO_TEST_OUTPUT_DIR) / "sil_trace.csv";
  const fs::path plot = fs::path(SLIMO_TEST_OUTPUT_DIR) / "sil_plot";
  const auto r = run_slimo("sil --step 0.04 --duration 0.1 --trace " + trace.string() + " --plot " +
                           plot.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream f(trace);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header,
            "t,i,n,theta,s,u,u_eq,w1,reference,e_n,w_n,e_1,x_R,speed_limited,"
            "current_limited,sliding");
  EXPECT_GT(fs::file_size(fs::path(plot).concat(".png")), 1000u);
  // The time-optimal bound's profile, dashed over theta, n and i, from its own data.
  const std::string bound = testing::slurp(fs::path(plot).concat(".bound.csv"));
  EXPECT_EQ(bound.substr(0, 12), "t,i,n,theta\n");
  EXPECT_NE(testing::slurp(fs::path(plot).concat(".gp")).find("sil_plot.bound.csv"),
            std::string::npos);
  EXPECT_GT(fs::file_size(fs::path(plot).concat(".svg")), 1000u);
}

// --plot FILE.EXT writes exactly that format, for the SIL's figure and the sweep's root locus,
// and refuses an extension gnuplot is not asked to write (issue 16, 5).
TEST(SilCli, APlotIsWrittenInTheFormatItsNameSays) {
  const fs::path dir = SLIMO_TEST_OUTPUT_DIR;
  const auto magic = [](const fs::path& file, std::size_t n) {
    return testing::slurp(file).substr(0, n);
  };
  for (const char* command : {"sil --duration 0.05 --plot ",
                              "sweep --plant two-mass --structure two-mass-complete --vary "
                              "T_L=0.01:0.02:0.005 --out "}) {
    const std::string name = std::string(command).starts_with("sil") ? "fmt_sil" : "fmt_sweep";
    const std::string args =
        std::string(command).starts_with("sil")
            ? command + (dir / name).string()
            : command + (dir / (name + ".csv")).string() + " --plot " + (dir / name).string();
    const auto pdf = run_slimo(args + ".pdf");
    ASSERT_EQ(pdf.status, 0) << pdf.err;
    EXPECT_EQ(magic(dir / (name + ".pdf"), 5), "%PDF-") << name;
    EXPECT_FALSE(fs::exists(dir / (name + ".pdf.png"))) << name;
    EXPECT_FALSE(fs::exists(dir / (name + ".pdf.svg"))) << name;
    const auto png = run_slimo(args + ".png");
    ASSERT_EQ(png.status, 0) << png.err;
    EXPECT_EQ(magic(dir / (name + ".png"), 4), "\x89PNG") << name;
    const auto jpg = run_slimo(args + ".jpg");
    EXPECT_EQ(jpg.status, 2) << name;
    EXPECT_NE(jpg.err.find("gnuplot figures are .png, .svg or .pdf, not .jpg"), std::string::npos)
        << jpg.err;
    EXPECT_FALSE(fs::exists(dir / (name + ".jpg"))) << name;
  }
}

// The data rows' times of a CSV trace.
std::vector<double> trace_times(const fs::path& trace) {
  std::ifstream f(trace);
  std::string line;
  std::getline(f, line);  // the header
  std::vector<double> t;
  while (std::getline(f, line)) {
    t.push_back(std::stod(line.substr(0, line.find(','))));
  }
  return t;
}

TEST(SilCli, TraceRateGivesRowsAtThatRateInEveryMode) {
  const fs::path trace = fs::path(SLIMO_TEST_OUTPUT_DIR) / "sil_rate.csv";
  for (const std::string mode : {"hybrid-real", "hybrid-pwm", "continuous-ideal"}) {
    const auto r = run_slimo("sil --mode " + mode + " --duration 0.2 --trace-rate 500 --trace " +
                             trace.string());
    ASSERT_EQ(r.status, 0) << mode << r.err;
    const auto t = trace_times(trace);
    ASSERT_EQ(t.size(), 101U) << mode;
    for (std::size_t k = 0; k < t.size(); ++k) {
      EXPECT_NEAR(t[k], static_cast<double>(k) / 500.0, 1e-9) << mode << " row " << k;
    }
  }
  // With the events: the instants and every switching, far more rows.
  const auto r =
      run_slimo("sil --duration 0.2 --trace-rate 500 --trace-events --trace " + trace.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(trace_times(trace).size(), 1000U);
}

TEST(SilCli, ExplicitGainsAndAllModes) {
  for (const char* mode : {"hybrid-real", "hybrid-ideal", "hybrid-pwm"}) {
    const auto r = run_slimo(std::string("sil --json --step 0.04 --duration 0.2 --mode ") + mode +
                             " --gains K_n=39.91,K_theta=17.5,K_R=1.091,K_w=8.774");
    ASSERT_EQ(r.status, 0) << mode << r.err;
    EXPECT_NEAR(r.json()["overshoot_pct"].get<double>(), 5.0, 1.5) << mode;
  }
  for (const char* mode : {"continuous-real", "continuous-ideal"}) {
    const auto r = run_slimo(std::string("sil --json --structure position --poles=-80+80j "
                                         "--step 0.04 --duration 0.2 --mode ") +
                             mode);
    ASSERT_EQ(r.status, 0) << mode << r.err;
    EXPECT_NEAR(r.json()["overshoot_pct"].get<double>(), 4.3, 0.5) << mode;
  }
}

TEST(SilCli, ScenarioFilesAndOverrides) {
  const std::string scenario =
      std::string(SLIMO_SOURCE_DIR) + "/scenarios/fig-5-33-bench-fixed-limit.toml";
  const auto fixed = run_slimo("sil --scenario " + scenario + " --json");
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  EXPECT_GE(fixed.json()["current_limit_reversals"].get<int>(), 2);
  const auto cured = run_slimo("sil --scenario " + scenario + " --speed-limit segments:6 --json");
  ASSERT_EQ(cured.status, 0) << cured.err;
  EXPECT_LE(cured.json()["current_limit_reversals"].get<int>(), 1);
}

void expect_error(const std::string& args, const std::string& message) {
  const auto r = run_slimo(args);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
}

TEST(SilCli, BadScenariosNameFileLineAndKey) {
  const auto unknown = write("bad_key.toml", "[run]\nmode = \"hybrid-real\"\nspeeed = \"ideal\"\n");
  expect_error("sil --scenario " + unknown.string(),
               "bad_key.toml:3: unknown key 'speeed' in [run]");
  const auto type =
      write("bad_type.toml", "[limits]\nn_max = \"fast\"\n[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_error("sil --scenario " + type.string(),
               "bad_type.toml:2: 'n_max' in [limits]: 'fast' is not a finite number, per-unit, "
               "or with a unit of a speed (rad/s, rpm)");
  const auto boolean =
      write("bad_type_bool.toml", "[limits]\nn_max = true\n[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_error("sil --scenario " + boolean.string(),
               "bad_type_bool.toml:2: 'n_max' in [limits] must be a number");
  const auto order = write("bad_order.toml",
                           "[[setpoint]]\nt = 0.5\nvalue = 1\n[[setpoint]]\nt = 0.1\nvalue = 2\n");
  expect_error("sil --scenario " + order.string(),
               "bad_order.toml:4: [[setpoint]] times must be >= 0");
  const auto none = write("no_setpoint.toml", "[run]\nmode = \"hybrid-real\"\n");
  expect_error("sil --scenario " + none.string(), "a scenario needs at least one [[setpoint]]");
  const auto friction =
      write("bad_friction.toml", "[friction]\ncoulomb = -1\n[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_error("sil --scenario " + friction.string(),
               "bad_friction.toml:2: 'coulomb' in [friction] must be >= 0");
  expect_error("sil --mode turbo", "--mode turbo: unknown mode; use one of");
  expect_error("sil --speed tacho", "--speed tacho: unknown speed; use difference");
  expect_error("sil --gains K_x=1", "K_x is not a gain of this structure");
  expect_error("sil --gains K_thetaL=1",  // the two-mass name of K_theta
               "--gains K_thetaL=1: K_thetaL is not a gain of this structure; use one of k_i, K_n, "
               "K_theta, K_R, K_w");
  expect_error("sil --duration -1", "--duration -1: the duration must be > 0");
  expect_error("sil --delay 0.01", "--delay 0.01: the delay must be in [0, T_E");
  expect_error("sil --plant two-mass --mode continuous-real",
               "simulate the two-mass plant with --mode hybrid-real");
  expect_error("sil --friction 0.1,0.2", "--friction 0.1,0.2: needs STATIC >= COULOMB >= 0");
  expect_error("sil --torque-step 0.3", "--torque-step '0.3': write T0:M_R");
  expect_error("sil --torque-step -1:0.2", "T0 must be >= 0");
  const auto motor =
      write("bad_motor_friction.toml",
            "[motor_friction]\ncoulomb = 0.2\nstiction = 0.1\n[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_error("sil --scenario " + motor.string(),
               "bad_motor_friction.toml:1: [motor_friction] stiction must be >= coulomb");
}

TEST(SilCli, TwoMassTraceHasTheMotorSideAndTheScrew) {
  const auto trace = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "two_mass_trace.csv";
  const auto r = run_slimo(
      "sil --plant two-mass --structure two-mass-partial --step 0.05 --duration 0.3 "
      "--friction 0.1,0.08 --torque-step 0.2:0.05 --json --trace " +
      trace.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  EXPECT_GT(j["load_stick_slip_transitions"].get<int>(), 0);  // starts stuck, breaks loose
  EXPECT_GT(j["torque_step_peak_deviation"].get<double>(), 0.0);
  EXPECT_GE(j["final_error_rms"].get<double>(), 0.0);
  std::ifstream in(trace);
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find(",m_t,n_M,theta_M,load_stuck"), std::string::npos) << header;
}

TEST(SilCli, SpeedDefaultsToWhatTheDesignModels) {
  const std::string run =
      "sil --plant two-mass --structure two-mass-load --step 0.04 --duration 0.2 --json";
  const auto by_default = run_slimo(run);
  const auto difference = run_slimo(run + " --speed difference");
  const auto ideal = run_slimo(run + " --speed ideal");
  ASSERT_EQ(by_default.status, 0) << by_default.err;
  EXPECT_EQ(by_default.json()["overshoot_pct"], difference.json()["overshoot_pct"]);
  EXPECT_NE(by_default.json()["overshoot_pct"], ideal.json()["overshoot_pct"]);
  EXPECT_EQ(by_default.json()["speed"], "difference");
  EXPECT_EQ(ideal.json()["speed"], "ideal");
}

// The rigid drive's design assumes the instantaneous speed; the drive, which has an encoder
// only, runs it with the digital observer (3.10): the parameter file, the run's "speed" and the
// trace all say so -- the default trace is --speed observer's byte for byte, not --speed
// ideal's.
TEST(SilCli, TheRigidDrivesDefaultSpeedIsTheObserver) {
  const fs::path dir = fs::path(SLIMO_TEST_OUTPUT_DIR) / "speed_default";
  fs::create_directories(dir);
  const auto set = dir / "bench.toml";
  ASSERT_EQ(run_slimo("design --params-out " + set.string()).status, 0);
  EXPECT_NE(testing::slurp(set).find("speed_source = \"observer\""), std::string::npos);
  const auto trace = [&](const std::string& name, const std::string& flags) {
    const auto path = dir / (name + ".csv");
    const auto r = run_slimo("sil --duration 0.3 --json --trace " + path.string() + flags);
    EXPECT_EQ(r.status, 0) << r.err;
    return std::pair{r.json()["speed"].get<std::string>(), testing::slurp(path)};
  };
  const auto [default_speed, default_trace] = trace("default", "");
  const auto [observer_speed, observer_trace] = trace("observer", " --speed observer");
  const auto [ideal_speed, ideal_trace] = trace("ideal", " --speed ideal");
  EXPECT_EQ(default_speed, "observer");
  EXPECT_EQ(default_trace, observer_trace);
  EXPECT_NE(default_trace, ideal_trace);
  EXPECT_EQ(ideal_speed, "ideal");
  const auto help = run_slimo("sil --help");
  EXPECT_NE(help.out.find("observer for a design on the instantaneous"), std::string::npos)
      << help.out;
}

TEST(SilCli, EveryScenarioFileRuns) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(SLIMO_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".toml") {
      continue;
    }
    const auto r = run_slimo("sil --scenario " + entry.path().string() + " --duration 0.05 --json");
    ASSERT_EQ(r.status, 0) << entry.path() << "\n" << r.err;
    EXPECT_DOUBLE_EQ(r.json()["sim_seconds"].get<double>(), 0.05) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 10);
}

// A controller on an SLCAN line is a board: slimo sil cannot start it as a second process.
TEST(SilCli, SilRefusesAnSlcanBusItCannotStartAControllerOn) {
  const auto r = run_slimo("sil --bus slcan:tcp:127.0.0.1:9 --duration 0.01");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("slimo plant"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace slimo
