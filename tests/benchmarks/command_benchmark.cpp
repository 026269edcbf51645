// What a user gets from the command (issues 15 and 19): `slimo sil ... --json` as a whole process,
// start-up, the design and the JSON included, beside the warm in-process loops of
// sil_benchmark.cpp. Each iteration spawns a fresh process (cold memory, a new address space),
// reads its JSON and waits for it; sim_s_per_wall_s is the simulated time over the process's
// wall time, internal_x the run's own figure (the result's sim_seconds / wall_seconds).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawn

namespace {

// Runs SLIMO_BINARY with `args`, returns its standard output; throws if it cannot be started or
// does not exit 0.
std::string run_command(const std::vector<std::string>& args) {
  std::vector<std::string> words{SLIMO_BINARY};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(words.size() + 1);
  for (auto& w : words) {
    argv.push_back(w.data());
  }
  argv.push_back(nullptr);
  std::array<int, 2> pipe_fds{};
  if (::pipe(pipe_fds.data()) != 0) {
    throw std::runtime_error(std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (spawned != 0) {
    ::close(pipe_fds[0]);
    throw std::runtime_error(std::string("cannot start slimo: ") + std::strerror(spawned));
  }
  std::string out;
  std::array<char, 4096> buffer{};
  for (ssize_t n = 0; (n = ::read(pipe_fds[0], buffer.data(), buffer.size())) > 0;) {
    out.append(buffer.data(), static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("slimo exited with status " + std::to_string(status));
  }
  return out;
}

void measure_command(benchmark::State& state, const std::vector<std::string>& args) {
  double simulated = 0.0, wall = 0.0, internal = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto j = nlohmann::json::parse(run_command(args));
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated += j["sim_seconds"].get<double>();
    internal += j["wall_seconds"].get<double>();
  }
  state.counters["sim_s_per_wall_s"] = simulated / wall;
  state.counters["internal_x"] = simulated / internal;
}

// The bench move of fig. 5.34 and its rest, hybrid-real over the in-process bus (the default).
void BM_Command_Sil_HybridReal_10s(benchmark::State& s) {
  measure_command(s, {"sil", "--duration", "10", "--json"});
}
void BM_Command_Sil_HybridReal_60s(benchmark::State& s) {
  measure_command(s, {"sil", "--duration", "60", "--json"});
}
void BM_Command_Sil_HybridPwm_2s(benchmark::State& s) {
  measure_command(s, {"sil", "--mode", "hybrid-pwm", "--duration", "2", "--json"});
}
// The two-mass axis, partial structure, dry friction on the load (the benchmark's case).
void BM_Command_Sil_TwoMassWithFriction_10s(benchmark::State& s) {
  measure_command(s, {"sil", "--plant", "two-mass", "--friction", "0.1,0.08", "--step", "0.05",
                      "--duration", "10", "--json"});
}

// A campaign as a whole process (issue 19): runs per second of the process, and per core-second
// as the campaign's own timing says (its description's runs_per_core_second).
void measure_campaign(benchmark::State& state, std::vector<std::string> args) {
  args.insert(args.begin(), "campaign");
  const auto table = std::filesystem::temp_directory_path() / "slimo_benchmark_campaign.csv";
  for (const char* a : {"--json", "--jobs", "1", "--out"}) {
    args.emplace_back(a);
  }
  args.push_back(table.string());
  double runs = 0.0, wall = 0.0, per_core = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto j = nlohmann::json::parse(run_command(args));
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    runs += j["runs"].get<double>();
    per_core += j["timing"]["runs_per_core_second"].get<double>();
  }
  state.counters["runs_per_s"] = runs / wall;
  state.counters["internal_runs_per_core_s"] = per_core / static_cast<double>(state.iterations());
}

// The bench move of fig. 5.34 on 200 inertias drawn around the design (T_m +-10 %, 1 sd).
void BM_Command_Campaign_Bench_200(benchmark::State& s) {
  measure_campaign(s, {"--draw", "T_m=normal:0.278:0.0278", "--samples", "200"});
}
// The two-mass axis with dry friction on the load, T_L, k_t and the friction drawn (1 s runs).
void BM_Command_Campaign_TwoMassWithFriction_100(benchmark::State& s) {
  measure_campaign(s, {"--plant", "two-mass", "--step", "0.05", "--duration", "1", "--draw",
                       "T_L=uniform:0.0096:0.0144", "--draw", "k_t=uniform:7.28:13.52", "--draw",
                       "friction=uniform:0.05:0.15", "--samples", "100"});
}

BENCHMARK(BM_Command_Sil_HybridReal_10s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Command_Sil_HybridReal_60s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Command_Sil_HybridPwm_2s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Command_Sil_TwoMassWithFriction_10s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Command_Campaign_Bench_200)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Command_Campaign_TwoMassWithFriction_100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
