#include "cli/design_command.hpp"
#include "cli/command_errors.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/design_options.hpp"
#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"
#include "design/design_error.hpp"
#include "design/design_report.hpp"
#include "parameters/parameter_file.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::cli {

namespace {

struct DesignCommandOptions {
  DesignOptions design;
  bool json = false;
  std::string params_out;
};

// The DAC is the board's, not the design's: a set whose current limit k_i i_max exceeds the
// default DAC (sil::DacSettings) is written, but `slimo sil --params` refuses it unless the
// run's DAC can output that limit. Say so now rather than at the first run.
void warn_if_beyond_default_dac(const parameters::ParameterFile& set,
                                std::vector<std::string>& warnings) {
  const double limit = set.gains.record.k_i * set.limits.i_max;
  const double full_scale = sil::DacSettings{}.full_scale;
  if (limit > full_scale) {
    warnings.push_back(fmt::format(
        "the current limit k_i i_max = {} exceeds the default DAC full scale {}: a run of this "
        "set needs a DAC that outputs it ([run] dac_full_scale >= {}, slimo controller "
        "--dac-full-scale), or lower --i-max to at most {}",
        limit, full_scale, limit, full_scale / set.gains.record.k_i));
  }
}

int run(const DesignCommandOptions& options) {
  const DesignOptions& o = options.design;
  return report_errors("design", [&] {
    const parameters::DesignFields fields = o.with_defaults();
    const design::DesignRequest request = design_request(fields);
    const design::Limits limits = design_limits(fields, request);
    const design::DesignResult d = design::design_controller(request);
    // The warnings are the result's (its text or its JSON), said once: not on stderr as well.
    design::DesignAnalysis a = design::analyse(d, limits, o.step);
    if (!options.params_out.empty() && request.plant.kind == plant_models::PlantKind::StateSpace) {
      throw design::DesignError(
          "--params-out needs a motor plant (rigid or two-mass): the firmware runs those");
    }
    if (!options.params_out.empty()) {
      const parameters::ParameterFile set = parameters::from_design(d, a, limits);
      parameters::write_parameter_file(options.params_out, set);
      warn_if_beyond_default_dac(set, a.warnings);
    }
    if (options.json) {
      std::cout << design::design_json(d, a, limits).dump(2) << "\n";
    } else {
      std::cout << design::design_text(d, a, limits);
    }
    return 0;
  });
}

}  // namespace

void add_design_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<DesignCommandOptions>();
  CLI::App* cmd =
      app.add_subcommand("design",
                         "dimension the hybrid sliding-mode controller (thesis ch. 1-6); with no "
                         "flags, the thesis bench (fig. 5.34)");
  options->design.add_to(*cmd, "set-point step for the t_hg estimate (5.63)");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->add_option("--params-out", options->params_out, "write the parameter set (TOML)");
  cmd->callback([options, &exit_code] { exit_code = run(*options); });
}

}  // namespace slimo::cli
