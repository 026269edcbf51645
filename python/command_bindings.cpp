// The CLI's commands run in this process. The Python layer turns keyword arguments into the
// command's flags, so that a call means exactly what the command line means and answers what
// the command prints: one parser, one set of checks and messages, for both.
#include <cstddef>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "cli/command_errors.hpp"
#include "cli/commands.hpp"
#include "cli/sil_command.hpp"
#include "python/bindings.hpp"
#include "sil/sil_outputs.hpp"

namespace py = pybind11;

namespace slimo::python {

namespace {

// std::cout and std::cerr into strings while it lives: what the command prints is its answer.
class CapturedOutput {
 public:
  CapturedOutput()
      : out_(std::cout.rdbuf(out_text_.rdbuf())), err_(std::cerr.rdbuf(err_text_.rdbuf())) {}
  ~CapturedOutput() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  CapturedOutput(const CapturedOutput&) = delete;
  CapturedOutput& operator=(const CapturedOutput&) = delete;

  [[nodiscard]] std::string out() const { return out_text_.str(); }
  [[nodiscard]] std::string err() const { return err_text_.str(); }

 private:
  std::ostringstream out_text_, err_text_;  // before the saved buffers: they are made first
  std::streambuf* out_;
  std::streambuf* err_;
};

// A run's trace in memory, column by column, as the CSV trace names and converts it.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  // values[k]: column k, one entry per row
};

cli::TraceSink sink_into(Trace& trace) {
  return [&trace](bool two_mass, const sil::OutputUnits& units) {
    trace.columns = sil::trace_columns(two_mass, units);
    trace.values.assign(trace.columns.size(), {});
    return [&trace, two_mass, units, row = std::vector<double>()](const sil::TraceRow& r) mutable {
      sil::trace_values(r, two_mass, units, row);
      for (std::size_t k = 0; k < row.size(); ++k) {
        trace.values[k].push_back(row[k]);
      }
    };
  };
}

struct CommandRun {
  int status = 0;
  std::string out, err;
  Trace trace;
};

// The command `name` with `args`, as `slimo NAME ARGS...` runs it; failures are reported as
// JSON on the captured stderr, as with --json on the command line.
void run_command(const std::string& name, const std::vector<std::string>& args, bool trace,
                 CommandRun& run) {
  CLI::App app{"slimo"};
  app.require_subcommand(1);
  int exit_code = 0;
  if (name == "sil") {
    cli::add_sil_command(app, exit_code, trace ? sink_into(run.trace) : cli::TraceSink{});
  } else if (const cli::Command* command = cli::find_command(name)) {
    command->add(app, exit_code);
  } else {
    throw py::value_error("unknown command '" + name + "'");
  }
  std::vector<std::string> line = {"slimo", name};
  line.insert(line.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(line.size());
  for (std::string& word : line) {
    argv.push_back(word.data());
  }
  // std::cout and the failure format are the process's: one command at a time, whatever the
  // Python threads.
  static std::mutex one_at_a_time;
  const std::scoped_lock lock(one_at_a_time);
  cli::report_failures_as_json(true);
  CapturedOutput captured;
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {  // as main() reports it
    cli::report_failure(name, cli::kExitBadInput, e.what());
    exit_code = cli::kExitBadInput;
  }
  run.status = exit_code;
  run.out = captured.out();
  run.err = captured.err();
}

py::dict to_python(const CommandRun& run) {
  py::dict trace;
  for (std::size_t k = 0; k < run.trace.columns.size(); ++k) {
    const std::vector<double>& v = run.trace.values[k];
    trace[py::str(run.trace.columns[k])] =
        py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
  }
  py::dict d;
  d["status"] = run.status;
  d["stdout"] = run.out;
  d["stderr"] = run.err;
  d["trace"] = trace;
  return d;
}

}  // namespace

void add_command_bindings(py::module_& m) {
  m.def(
      "run_command",
      [](const std::string& name, const std::vector<std::string>& args, bool trace) {
        CommandRun run;
        {
          const py::gil_scoped_release unlocked;  // the run touches no Python object
          run_command(name, args, trace, run);
        }
        return to_python(run);
      },
      py::arg("name"), py::arg("args"), py::arg("trace") = false,
      "Runs `slimo NAME ARGS...` in this process: {status, stdout, stderr (a failure's JSON), "
      "trace (sil with trace=True: the --trace columns as arrays)}.");
}

}  // namespace slimo::python
