// The SIL's trace figure (`slimo sil --plot`), read from the gnuplot script it leaves beside the
// figure: units on every axis, a time label on every panel, legends outside the data, w_1 over
// the current, m_t in its own panel, a zoom of a few bridge periods, u framed beyond ±u_max, the
// set point named for its quantity and the torque steps marked; for the rigid drive, the
// two-mass axis, the speed structure, the hybrid and the continuous modes.
#include <algorithm>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;
using testing::slurp;

// One panel of the script: what its `set` lines and its `plot` say.
struct PanelScript {
  std::string text;  // the panel's lines
  std::string xlabel, ylabel, yrange, plot;
  double x_from = 0.0, x_to = 0.0;
  double rmargin = 0.0, key_x = 0.0;  // screen fractions: the graph's right edge, the legend's
  std::vector<double> marks;          // the vertical lines' times
};

std::string match(const std::string& text, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(pattern)) ? m[1].str() : std::string();
}

double number(const std::string& text, const std::string& pattern) {
  const std::string value = match(text, pattern);
  return value.empty() ? -1e300 : std::stod(value);
}

// The panels of a script: each begins at its left margin.
std::vector<PanelScript> panels(const std::string& gp) {
  std::vector<PanelScript> out;
  const std::string start = "set lmargin at screen";
  for (std::size_t at = gp.find(start); at != std::string::npos;) {
    const std::size_t next = gp.find(start, at + 1);
    PanelScript p;
    p.text = gp.substr(at, next == std::string::npos ? std::string::npos : next - at);
    p.xlabel = match(p.text, R"re(set xlabel '([^']*)')re");
    p.ylabel = match(p.text, R"re(set ylabel "([^"]*)")re");
    p.yrange = match(p.text, R"re(set yrange (\S+))re");
    p.plot = match(p.text, R"re((plot [\s\S]*?)\nunset)re");
    p.x_from = number(p.text, R"re(set xrange \[([^:]+):)re");
    p.x_to = number(p.text, R"re(set xrange \[[^:]+:([^\]]+)\])re");
    p.rmargin = number(p.text, R"re(set rmargin at screen (\S+))re");
    p.key_x = number(p.text, R"re(set key at screen ([^,]+),)re");
    const std::regex arrow(R"re(set arrow from ([^,]+), graph 0)re");
    for (auto it = std::sregex_iterator(p.text.begin(), p.text.end(), arrow);
         it != std::sregex_iterator(); ++it) {
      p.marks.push_back(std::stod((*it)[1].str()));
    }
    out.push_back(p);
    at = next;
  }
  return out;
}

// A run with --plot NAME.png: its JSON result, the figure's script and the data's header.
struct PlotRun {
  nlohmann::json result;
  std::vector<PanelScript> panels;
  std::vector<std::string> columns;  // of the plot's data

  // The 1-based data column of a trace column, as the script's `using ($1*…):N` names it.
  [[nodiscard]] std::string using_column(const std::string& name) const {
    const auto at = std::ranges::find(columns, name);
    return at == columns.end() ? "?" : "):" + std::to_string(at - columns.begin() + 1) + " ";
  }
  // The panel whose y label begins with `label`.
  [[nodiscard]] const PanelScript& panel(const std::string& label, int which = 0) const {
    for (const auto& p : panels) {
      if (p.ylabel.starts_with(label) && which-- == 0) {
        return p;
      }
    }
    throw std::runtime_error("no panel " + label);
  }
};

PlotRun run_plot(const std::string& name, const std::string& args) {
  const fs::path png = fs::path(SLIMO_TEST_OUTPUT_DIR) / (name + ".png");
  const auto r = run_slimo("sil " + args + " --json --plot " + png.string());
  EXPECT_EQ(r.status, 0) << r.err;
  PlotRun run{r.json(), panels(slurp(fs::path(png).replace_extension(".gp"))), {}};
  std::string header = slurp(fs::path(png).replace_extension(".plot.csv"));
  header = header.substr(0, header.find('\n'));
  for (std::size_t at = 0; at <= header.size();) {
    const std::size_t comma = std::min(header.find(',', at), header.size());
    run.columns.push_back(header.substr(at, comma - at));
    at = comma + 1;
  }
  EXPECT_GT(fs::file_size(png), 1000U) << name;
  return run;
}

// Where a curve titled `title` sits among a panel's curves; npos when absent.
std::size_t curve_at(const PanelScript& p, const std::string& title) {
  return p.plot.find("title \"" + title + "\"");
}

// The line width of the curve titled `title`.
double line_width(const PanelScript& p, const std::string& title) {
  const std::size_t at = curve_at(p, title);
  const std::size_t from = p.plot.rfind("with ", at);
  return number(p.plot.substr(from, at - from), R"re(lw (\S+))re");
}

// Every panel names its time axis and the base of its per-unit values (the data are per-unit
// whatever --units: the SI run's axes say so too), and keeps its legend right of its graph.
TEST(SilPlot, EveryPanelHasItsTimeItsUnitAndItsLegendOutsideTheData) {
  for (const std::string units : {"pu", "si"}) {
    const PlotRun run = run_plot("plot_units_" + units, "--duration 0.05 --units " + units);
    ASSERT_EQ(run.panels.size(), 7U);  // theta, n, i, s; the zoom's i, s, u
    EXPECT_EQ(run.columns.front(), "t") << "the plot's data stay per-unit";
    for (const auto& p : run.panels) {
      EXPECT_EQ(p.xlabel, "t [ms]") << p.text;
      EXPECT_NE(p.ylabel.find("[p.u. of "), std::string::npos) << p.text;
      EXPECT_GT(p.key_x, p.rmargin) << p.text;
    }
  }
}

// w_1 is drawn after the current, thicker: the reference shows over the ripple.
TEST(SilPlot, TheCurrentReferenceIsDrawnOverTheCurrent) {
  const PlotRun run = run_plot("plot_w1", "--duration 0.05");
  for (const int which : {0, 1}) {  // the whole run and the zoom
    const PanelScript& p = run.panel("i [p.u. of I_n]", which);
    ASSERT_NE(curve_at(p, "w_1"), std::string::npos) << p.plot;
    EXPECT_GT(curve_at(p, "w_1"), curve_at(p, "i")) << p.plot;
    EXPECT_GT(line_width(p, "w_1"), line_width(p, "i")) << p.plot;
  }
}

// The zoom spans a few periods of the bridge at the run's measured switching frequency, from the
// step on: the thesis bench at 3 kHz and the Maxon motor at some 45 kHz, where a fixed 3 ms
// window held a solid block of 140 periods.
TEST(SilPlot, TheZoomSpansAFewPeriodsOfTheSwitching) {
  for (const std::string plant : {"rigid", "maxon-f2260-881"}) {
    const PlotRun run = run_plot("plot_zoom_" + plant, "--plant " + plant + " --duration 0.03");
    const double f_c = run.result["max_switching_hz"].get<double>();
    ASSERT_GT(f_c, 1000.0) << plant;
    const PanelScript& u = run.panel("u [p.u. of U_n]");
    const double periods = (u.x_to - u.x_from) * 1e-3 * f_c;
    EXPECT_GE(periods, 4.0) << plant << "\n" << u.text;
    EXPECT_LE(periods, 15.0) << plant << "\n" << u.text;
    EXPECT_GE(u.x_from, 0.0) << plant;  // the step is at t = 0
    // It holds the instant s first reached the surface.
    const double reached_ms = run.result["t_hg_s"].get<double>() * 1e3;
    EXPECT_LT(u.x_from, reached_ms) << plant;
    EXPECT_GT(u.x_to, reached_ms) << plant;
    EXPECT_EQ(run.panel("s [p.u.", 1).x_to, u.x_to) << plant;
  }
}

// A bridge that never switches (the ideal loop) still gets a zoom after the step.
TEST(SilPlot, AnIdealLoopGetsAZoomAfterTheStep) {
  const PlotRun run = run_plot("plot_zoom_ideal", "--mode continuous-ideal --duration 0.03");
  ASSERT_EQ(run.result["max_switching_hz"].get<double>(), 0.0);
  const PanelScript& u = run.panel("u [p.u. of U_n]");
  EXPECT_EQ(u.x_from, 0.0);
  EXPECT_GT(u.x_to, 0.0);
  EXPECT_LE(u.x_to, 30.0);
}

// u is framed beyond ±u_max (the simulated plant's, here raised by --set) so that its levels
// never lie on the border.
TEST(SilPlot, TheBridgeVoltageIsFramedBeyondItsLevels) {
  const PlotRun run = run_plot("plot_u", "--duration 0.03 --set u_max=1.3");
  const std::string range = run.panel("u [p.u. of U_n]").yrange;
  const double low = number(range, R"re(\[([^:]+):)re");
  const double high = number(range, R"re(:([^\]]+)\])re");
  EXPECT_LT(low, -1.3 * 1.05) << range;
  EXPECT_GT(low, -1.3 * 1.5) << range;
  EXPECT_GT(high, 1.3 * 1.05) << range;
  EXPECT_LT(high, 1.3 * 1.5) << range;
  EXPECT_NE(run.panel("u [p.u. of U_n]").plot.find(run.using_column("u")), std::string::npos);
}

// The two-mass axis: both sides of θ and n, and m_t in a panel of its own, not the current's.
TEST(SilPlot, TheTwoMassAxisDrawsTheTransmissionTorqueInItsOwnPanel) {
  const PlotRun run = run_plot("plot_two_mass",
                               "--plant two-mass --structure two-mass-partial --kw zi:-148 "
                               "--speed difference --step 0.05 --duration 0.05");
  ASSERT_EQ(run.panels.size(), 8U);
  const std::string m_t = run.using_column("m_t");
  const PanelScript& torque = run.panel("m_t [p.u. of M_n]");
  EXPECT_NE(torque.plot.find(m_t), std::string::npos) << torque.plot;
  EXPECT_EQ(run.panel("i [p.u. of I_n]").plot.find(m_t), std::string::npos);
  for (const char* title : {"θ_L", "θ_M", "set point θ_c"}) {
    EXPECT_NE(curve_at(run.panel("θ [p.u."), title), std::string::npos) << title;
  }
  for (const char* title : {"n_L", "n_M"}) {
    EXPECT_NE(curve_at(run.panel("n [p.u."), title), std::string::npos) << title;
  }
}

// The speed structure's set point is n_c, drawn with the speed; the position has none.
TEST(SilPlot, TheSpeedStructuresSetPointIsTheSpeed) {
  const PlotRun run = run_plot("plot_speed", "--structure speed --duration 0.05");
  const PanelScript& n = run.panel("n [p.u. of Ω_n]");
  ASSERT_NE(curve_at(n, "set point n_c"), std::string::npos) << n.plot;
  EXPECT_NE(n.plot.find(run.using_column("reference")), std::string::npos) << n.plot;
  EXPECT_EQ(run.panel("θ [p.u.").plot.find("set point"), std::string::npos);
  const PlotRun position = run_plot("plot_position", "--duration 0.05");
  EXPECT_NE(curve_at(position.panel("θ [p.u."), "set point θ_c"), std::string::npos);
  EXPECT_EQ(position.panel("n [p.u.").plot.find("set point"), std::string::npos);
}

// Each change of the load torque is a vertical line on every panel of the whole run (the first
// panel says to what it steps), and on the zoom's only where the zoom holds it; the hybrid and
// the continuous runs alike.
TEST(SilPlot, TheTorqueStepsAreMarked) {
  for (const std::string mode : {"hybrid-real", "continuous-real"}) {
    const PlotRun run =
        run_plot("plot_torque_" + mode, "--mode " + mode +
                                            " --duration 0.05 --torque-step 0.03:0.2 "
                                            "--torque-step 0.04:-0.1");
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(run.panels[k].marks, (std::vector<double>{30.0, 40.0})) << run.panels[k].text;
    }
    EXPECT_NE(run.panels[0].text.find("set label 'm_r = 0.2'"), std::string::npos) << mode;
    EXPECT_NE(run.panels[0].text.find("set label 'm_r = -0.1'"), std::string::npos) << mode;
    for (std::size_t k = 4; k < run.panels.size(); ++k) {
      EXPECT_TRUE(run.panels[k].marks.empty()) << run.panels[k].text;
    }
  }
  const PlotRun none = run_plot("plot_torque_none", "--duration 0.03 --torque 0.1");
  for (const auto& p : none.panels) {
    EXPECT_TRUE(p.marks.empty()) << "a torque from the start is no step\n" << p.text;
  }
}

// A run longer than two seconds has its time in seconds; the zoom stays in ms.
TEST(SilPlot, ALongRunIsDrawnInSeconds) {
  const PlotRun run = run_plot("plot_long", "--duration 2.5 --trace-rate 2000");
  EXPECT_EQ(run.panel("θ [p.u.").xlabel, "t [s]");
  EXPECT_EQ(run.panel("θ [p.u.").x_to, run.result["sim_seconds"].get<double>());
  EXPECT_EQ(run.panel("u [p.u.").xlabel, "t [ms]");
}

}  // namespace
}  // namespace slimo
