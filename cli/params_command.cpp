#include "cli/params_command.hpp"
#include "cli/command_errors.hpp"

#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/output_file.hpp"
#include "io/output_paths.hpp"
#include "parameters/firmware_parameters.hpp"

namespace slimo::cli {

namespace {

struct ParamsOptions {
  std::string file;
  std::string out;
  bool json = false;
};

int run(const ParamsOptions& o) {
  return report_errors("params", [&] {
    io::check_distinct({{"the parameter file", o.file}, {"--out", o.out}});
    const parameters::ParameterFile set = parameters::read_parameter_file(o.file);
    const firmware::ParameterSet binary = parameters::to_valid_firmware(set, o.file);
    if (!o.out.empty()) {
      io::write_file(o.out,
                     std::string_view(reinterpret_cast<const char*>(&binary), sizeof(binary)),
                     io::OutputFile::Mode::Binary);
    }
    if (o.json) {
      std::cout << nlohmann::json{{"file", o.file},
                                  {"valid", true},
                                  {"size", sizeof(binary)},
                                  {"version", binary.version},
                                  {"crc", fmt::format("0x{:08X}", binary.crc)}}
                       .dump(2)
                << "\n";
    } else {
      std::cout << fmt::format("{}: valid parameter set, {} bytes, version {}, CRC 0x{:08X}\n",
                               o.file, sizeof(binary), binary.version, binary.crc);
    }
    return 0;
  });
}

}  // namespace

void add_params_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ParamsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "params", "check a TOML parameter set with the firmware's rules; write the binary set");
  cmd->add_option("file", options->file, "TOML parameter file (slimo design --params-out)")
      ->required();
  cmd->add_option("--out", options->out, "write the binary set (what NVM stores)");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->callback([options, &exit_code] { exit_code = run(*options); });
}

}  // namespace slimo::cli
