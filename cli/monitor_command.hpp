// `slimo monitor --bus B [--node N] [--duration S] [--refresh MS] [--plain] [--plot-live FILE]`:
// a live view of a drive on a bus (can/drive_monitor): every message's latest signals, refreshed
// in place on a terminal, or written view after view (--plain, or when stdout is no terminal);
// with --plot-live a figure of the last seconds' telemetry, redrawn every second.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_monitor_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
