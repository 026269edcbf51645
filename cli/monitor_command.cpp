#include "cli/monitor_command.hpp"
#include "cli/command_errors.hpp"
#include "cli/numbers.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "can/bus_factory.hpp"
#include "can/drive_monitor.hpp"
#include "io/output_file.hpp"
#include "plot/gnuplot.hpp"

namespace slimo::cli {

namespace {

struct MonitorOptions {
  std::string bus;
  int node = 1;
  double duration = 0.0;  // s; 0: until interrupted
  int refresh_ms = 200;
  bool plain = false;
  std::string plot_live;  // a figure of the last seconds' telemetry, redrawn as it comes
};

// How often the live figure is redrawn: gnuplot is a process; once a second is live enough.
constexpr auto kPlotPeriod = std::chrono::seconds(1);

// The telemetry of the last kTelemetryWindowUs as a figure (FILE.png, .svg or .pdf; its data
// FILE.live.csv and script FILE.gp beside it): theta, n and w_1 against the bus's time, each
// in its panel, per-unit.
void draw_live(const std::filesystem::path& plot, const can::DriveMonitor& m,
               const std::string& title) {
  std::filesystem::path data = plot;
  data.replace_extension(".live.csv");
  std::string rows = "t_s,theta,n,w1\n";
  for (const auto& s : m.telemetry()) {
    rows += fmt::format("{:.6f},{:.9g},{:.9g},{:.9g}\n", static_cast<double>(s.time_us) * 1e-6,
                        s.theta, s.n, s.w1);
  }
  io::write_file(data, rows);
  if (m.telemetry().empty()) {
    return;  // nothing to draw yet: gnuplot refuses an empty table
  }
  using plot::quote;
  for (const auto& [format, file] : plot::outputs_for(plot, "--plot-live")) {
    const std::filesystem::path script = plot::script_for(file);
    std::string gp = plot::terminal(format, 1000, 900);
    gp += fmt::format(
        "set output {}\nset datafile separator ','\nset grid\nset key off\n"
        "set multiplot layout 3,1 title {} noenhanced\n"
        "set xlabel 't [s] (the bus time)'\n",
        quote(file), quote(title));
    for (const auto& [column, label] :
         {std::pair{2, "theta (per-unit of Theta_n)"}, std::pair{3, "n (per-unit of Omega_n)"},
          std::pair{4, "w_1 (per-unit: i = w_1 / k_i)"}}) {
      gp += fmt::format("set ylabel '{}'\nplot {} skip 1 using 1:{} with lines lw 1.5\n", label,
                        quote(data), column);
    }
    io::write_file(script, gp + "unset multiplot\n");
    plot::run(script);
  }
}

volatile std::sig_atomic_t interrupted = 0;
void interrupt(int /*signal*/) {
  interrupted = 1;
}

using Clock = std::chrono::steady_clock;

// The lines of a text, without their '\n'.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    lines.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return lines;
}

bool continuation_byte(char c) {
  return (static_cast<unsigned char>(c) & 0xC0U) == 0x80U;
}

// A line within `columns` characters (a UTF-8 character takes one column): a longer one is cut,
// its last column '>'.
std::string cut_to(const std::string& line, int columns) {
  int column = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (continuation_byte(line[i]) || ++column < columns) {
      continue;
    }
    std::size_t next = i + 1;  // is there a character after this one?
    while (next < line.size() && continuation_byte(line[next])) {
      ++next;
    }
    return next < line.size() ? line.substr(0, i) + ">" : line;
  }
  return line;
}

// The view's lines cut to a terminal of these columns and rows, so that redrawing it in place
// never scrolls: a wrapped line would push the view's top off the screen, and a view taller
// than rows - 1 lines ends with a line saying how many more there are (the cursor stays on the
// last row: no scroll either).
std::vector<std::string> fit_view(const std::string& view, int columns, int rows) {
  std::vector<std::string> lines = lines_of(view);
  const auto shown = static_cast<std::size_t>(std::max(rows - 1, 1));
  if (lines.size() > shown) {
    const std::size_t more = lines.size() - shown + 1;
    lines.resize(shown - 1);
    lines.push_back(fmt::format("  ... {} more lines (a taller terminal shows them)", more));
  }
  for (std::string& line : lines) {
    line = cut_to(line, columns);
  }
  return lines;
}

// The whole of a view in as few writes as the terminal takes (one, normally): stdout on a
// terminal is line-buffered, and a view written line by line is seen half-drawn by whoever
// looks in between (a user's eye as a flicker, tmux's capture as a missing line). A failure
// leaves standard output bad, as a failed `std::cout <<` would, for main to say so.
bool write_whole(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(STDOUT_FILENO, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      std::cout.setstate(std::ios::badbit);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// On a terminal the view replaces the last one, cut to the terminal's size of the moment (a
// resized window is followed): the first clears the screen (what was on it goes to the
// scrollback, as with `clear`); the later ones overwrite it from the top left, each line then
// erased to its end and the screen below the view cleared, so that no copy of a view reaches
// the scrollback (a terminal such as tmux keeps a screen cleared from its top left there).
// Off a terminal each view is written after the last, a blank line between, for a log or a
// test to read. False when it could not be written (stdout closed, a full disk): the monitor
// stops then, not at Ctrl-C.
bool show(const std::string& view, bool in_place, bool first) {
  if (!in_place) {
    return write_whole(view + "\n");
  }
  winsize size{};
  const bool known =
      ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0 && size.ws_row > 0;
  std::string screen = first ? "\x1b[H\x1b[2J" : "\x1b[H";
  for (const std::string& line :
       known ? fit_view(view, size.ws_col, size.ws_row) : lines_of(view)) {
    screen += line + "\x1b[K\n";
  }
  return write_whole(screen + "\x1b[J");
}

int run(const MonitorOptions& o) {
  return report_errors("monitor", [&] {
    if (!o.plot_live.empty()) {
      (void)plot::outputs_for(o.plot_live, "--plot-live");  // a format gnuplot writes, first
    }
    can::DriveMonitor monitor(static_cast<std::uint8_t>(o.node));
    const std::string title = fmt::format("slimo monitor: node {} on {}", o.node, o.bus);
    const auto draw = [&] {
      if (!o.plot_live.empty()) {
        draw_live(o.plot_live, monitor, title);
      }
    };
    if (o.bus == can::kInprocBus) {
      throw std::invalid_argument(
          "--bus inproc is the bus inside one process (one `slimo sil`): no other process can "
          "watch it; run the SIL on a bus processes share (--bus udp:GROUP[:PORT]) and monitor "
          "that");
    }
    draw();  // its (empty) data file: a missing or unwritable folder is refused before the bus
    const std::unique_ptr<can::CanBus> bus = can::open_bus(o.bus);
    const bool in_place = !o.plain && isatty(STDOUT_FILENO) == 1;
    std::signal(SIGINT, interrupt);
    std::signal(SIGTERM, interrupt);
    const Clock::time_point start = Clock::now();
    const auto elapsed = [&] {
      return std::chrono::duration<double>(Clock::now() - start).count();
    };
    std::int64_t now_us = 0;  // the bus's time: the latest frame's
    // A view that cannot be written ends the run (main says so).
    bool first = true;
    const auto shown = [&] {
      const bool written = show(monitor.render(title, now_us, bus->refusals()), in_place, first);
      first = false;
      return written;
    };
    if (!shown()) {  // listening from here on
      return kExitBadInput;
    }
    Clock::time_point next = start + std::chrono::milliseconds(o.refresh_ms);
    Clock::time_point next_plot = start + kPlotPeriod;
    while (interrupted == 0 && (o.duration <= 0.0 || elapsed() < o.duration)) {
      can::BusFrame f;
      if (bus->receive(f, std::chrono::milliseconds(20))) {
        monitor.take(f);
        now_us = std::max(now_us, f.time_us);
      }
      if (Clock::now() >= next) {
        if (!shown()) {
          return kExitBadInput;
        }
        next += std::chrono::milliseconds(o.refresh_ms);
      }
      if (Clock::now() >= next_plot) {
        draw();
        next_plot += kPlotPeriod;
      }
    }
    if (!shown()) {
      return kExitBadInput;
    }
    draw();
    if (monitor.frames() == monitor.unknown()) {
      report_failure(
          "monitor", kExitDivergence,
          fmt::format("no frame of node {} on {} in {:.3g} s", o.node, o.bus, elapsed()));
      return kExitDivergence;
    }
    return kExitOk;
  });
}

}  // namespace

void add_monitor_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "monitor",
      "a live view of a drive on a bus: state, fault, theta, n, w_1, the limiters, frame "
      "counters and refusals; exit 1 when no frame of the drive came");
  cmd->add_option("--bus", o->bus,
                  "udp:GROUP[:PORT] (python-can's udp_multicast), socketcan:IFACE, "
                  "slcan:tcp:HOST:PORT or slcan:PATH[@BAUD]")
      ->required();
  cmd->add_option("--node", o->node, "the drive's node id (1..63)")
      ->check(CLI::Range(1, 63))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration, "stop after this many seconds (0: at Ctrl-C)")
      ->check(bounded_number_check(0.0, 86400.0 * 365, "give seconds, such as 10"))
      ->capture_default_str();
  cmd->add_option("--refresh", o->refresh_ms, "milliseconds between views")
      ->check(CLI::Range(10, 60000))
      ->capture_default_str();
  cmd->add_flag("--plain", o->plain,
                "write view after view instead of refreshing in place (the default off a "
                "terminal)");
  cmd->add_option("--plot-live", o->plot_live,
                  "redraw the last 10 s of telemetry (theta, n, w_1) with gnuplot every second "
                  "into FILE.png, .svg or .pdf (an image viewer that reloads shows it live)");
  cmd->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace slimo::cli
