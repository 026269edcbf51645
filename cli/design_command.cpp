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
#include <nlohmann/json.hpp>

#include "cli/design_options.hpp"
#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"
#include "design/design_error.hpp"
#include "design/design_report.hpp"
#include "design/design_units.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::cli {

namespace {

struct DesignCommandOptions {
  DesignOptions design;
  bool json = false;
  std::string units = "pu";
  std::string params_out;
};

// The text's SI lines (--units si): every converted gain, limit and maximum with its unit.
std::string si_text(const nlohmann::json& si) {
  std::string text = "In SI, on the plant's bases (docs/units.md):\n";
  for (const auto& [group, title] : {std::pair{"gains", "gains"}, std::pair{"limits", "limits"},
                                     std::pair{"quantization_maxima", "quantization maxima"}}) {
    if (!si.contains(group)) {
      continue;
    }
    text += fmt::format("  {}:\n", title);
    for (const auto& [name, value] : si[group].items()) {
      if (value.is_number()) {
        text += fmt::format("    {:<20} = {:.6g}\n", name, value.get<double>());
      }
    }
  }
  return text;
}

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

// The design in SI; a state-space plant has no bases to convert on.
nlohmann::json in_si(const nlohmann::json& per_unit, const design::DesignResult& d) {
  try {
    return design::design_json_in_si(per_unit, d);
  } catch (const std::invalid_argument& e) {
    throw design::DesignError(fmt::format("--units si: {}", e.what()));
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
    const bool motor_plant = request.plant.kind != plant_models::PlantKind::StateSpace;
    if (!options.params_out.empty() && !motor_plant) {
      throw design::DesignError(
          "--params-out needs a motor plant (rigid or two-mass): the firmware runs those");
    }
    if (motor_plant) {
      // A design the firmware would refuse (a limit beyond float32, a gain it cannot hold)
      // is no design: the same validation as a download's, whether or not a file is asked.
      const parameters::ParameterFile set = parameters::from_design(d, a, limits);
      (void)parameters::to_valid_firmware(set, "the design");
      if (!options.params_out.empty()) {
        parameters::write_parameter_file(options.params_out, set);
        warn_if_beyond_default_dac(set, a.warnings);
      }
    }
    const nlohmann::json per_unit = design::design_json(d, a, limits);
    const bool si = options.units == "si";
    nlohmann::json result = si ? in_si(per_unit, d) : per_unit;
    if (!si) {
      result["units"] = "pu";
    }
    if (options.json) {
      std::cout << result.dump(2) << "\n";
    } else {
      std::cout << design::design_text(d, a, limits) << (si ? si_text(result) : std::string());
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
  cmd->add_option("--units", options->units,
                  "pu (per-unit, the default) or si: the gains, limits, quantization maxima and "
                  "speed segments in SI on the plant's bases, each key named with its unit")
      ->check(units_check());
  cmd->add_option("--params-out", options->params_out, "write the parameter set (TOML)");
  cmd->callback([options, &exit_code] { exit_code = run(*options); });
}

}  // namespace slimo::cli
