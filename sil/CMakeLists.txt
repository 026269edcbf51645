# Design library: host-only numerics that dimension the controller (thesis ch. 1-6).
add_library(slimo_design
  design/polynomial.cpp
  design/pole_list.cpp
  design/pole_placement.cpp
  design/zero_order_hold.cpp
  design/controller_structure.cpp
  design/reference_gain.cpp
  design/controller_design.cpp
  design/speed_limit_segments.cpp
  design/design_analysis.cpp
  design/design_report.cpp
  design/sensitivity_sweep.cpp
  design/sweep_table.cpp
  design/root_locus_plot.cpp)
target_include_directories(slimo_design PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_design PUBLIC slimo_plant_models Eigen3::Eigen fmt::fmt
                                          nlohmann_json::nlohmann_json
                                   PRIVATE slimo_warnings)

# Parameter and plant files (TOML).
add_library(slimo_parameters
  parameters/toml_reader.cpp
  parameters/parameter_file.cpp
  parameters/plant_file.cpp
  parameters/firmware_parameters.cpp
  parameters/scenario_file.cpp)
target_include_directories(slimo_parameters PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_parameters PUBLIC slimo_design slimo_firmware tomlplusplus::tomlplusplus
                                       PRIVATE fmt::fmt slimo_warnings)

# The SIL: plant and analog current loop on the exact trajectory, the firmware in lockstep.
add_library(slimo_simulation
  simulation/simulation_types.cpp
  simulation/hysteresis_current_loop.cpp
  simulation/hybrid_simulation.cpp
  simulation/continuous_simulation.cpp
  simulation/metrics.cpp
  simulation/sil_outputs.cpp)
target_include_directories(slimo_simulation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_simulation PUBLIC slimo_design slimo_plant_models slimo_firmware Eigen3::Eigen
                                              nlohmann_json::nlohmann_json fmt::fmt
                                       PRIVATE slimo_warnings)

# The command-line tool: build/bin/slimo.
add_library(slimo_cli
  cli/plant_options.cpp
  cli/design_options.cpp
  cli/design_command.cpp
  cli/sil_command.cpp
  cli/params_command.cpp
  cli/sweep_options.cpp
  cli/sweep_command.cpp)
target_include_directories(slimo_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_cli PUBLIC slimo_parameters slimo_simulation CLI11::CLI11
                                PRIVATE fmt::fmt slimo_warnings)

add_executable(slimo cli/main.cpp)
target_link_libraries(slimo PRIVATE slimo_cli slimo_warnings)

# CAN tools on the host: the candump log format.
add_library(slimo_can can/candump_log.cpp)
target_include_directories(slimo_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_can PRIVATE fmt::fmt slimo_warnings)
