// `slimo replay LOG [--bus B] [--speed X] [--loop N] [--map TO=FROM]... [--skip-gaps S]`
// plays a candump log with its recorded timing; `slimo replay LOG --check [--params FILE]`
// replays the recorded plant and host frames to this build's firmware in lockstep and
// compares every controller frame, exiting 1 at the first divergence.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_replay_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
