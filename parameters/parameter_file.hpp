// The TOML parameter file: what `slimo design --params-out` writes and `slimo sil --params`
// reads. It holds everything the controller runs with: the plant it was designed for, the
// structure, T_E, the gains, the limits and the speed-limit segments.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"
#include "firmware/parameter_set.hpp"
#include "parameters/toml_reader.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::parameters {

inline constexpr int kFormatVersion = 1;

// How the firmware measures speed (thesis 3.2.2-3.2.3).
struct MeasurementSettings {
  firmware::SpeedSource speed_source = firmware::SpeedSource::Difference;
  int difference_samples = 1;                                    // m of (3.7)
  std::array<double, 3> observer_poles{-600.0, -600.0, -600.0};  // rad/s
};

// The supervisor's limits and fault action (firmware/supervisor.hpp).
struct SupervisorSettings {
  firmware::FaultAction fault_action = firmware::FaultAction::ControlledStop;
  double travel_min = -1000.0;  // per-unit position of the controlled axis
  double travel_max = 1000.0;
  double max_speed = 1.5;        // per-unit; larger encoder steps are faults
  double command_timeout = 0.0;  // s; 0 = no watchdog
  double stop_ramp_time = 0.2;   // s
};

struct ParameterFile {
  plant_models::PlantParameters plant;
  design::Structure structure = design::Structure::PositionIntegrator;
  design::Method method = design::Method::Sampled;
  design::SpeedModel speed_model = design::SpeedModel::Ideal;
  double T_E = 2.5e-3;
  std::string kw = "zi";  // how K_w was chosen (informative)
  design::Gains gains;
  design::Limits limits;
  double k_mn = 0.0;  // speed-limiter coefficient (2.24, 6.81)
  std::vector<design::SpeedLimitSegment> speed_segments;
  MeasurementSettings measurement;
  SupervisorSettings supervisor;
};

// Builds the set from a design and its analysis (segments, k_mn).
[[nodiscard]] ParameterFile from_design(const design::DesignResult& d,
                                        const design::DesignAnalysis& a,
                                        const design::Limits& limits);

[[nodiscard]] std::string to_toml(const ParameterFile& p);

// Writes the file; throws std::runtime_error naming the file on failure.
void write_parameter_file(const std::filesystem::path& path, const ParameterFile& p);

// Reads and checks a file. Errors name the file, the line and the key:
// "params.toml:12: unknown key 'K_x' in [controller.gains]".
[[nodiscard]] ParameterFile read_parameter_file(const std::filesystem::path& path);

}  // namespace slimo::parameters
