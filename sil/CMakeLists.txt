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
  simulation/controller_link.cpp
  simulation/hybrid_simulation.cpp
  simulation/continuous_simulation.cpp
  simulation/metrics.cpp
  simulation/sil_outputs.cpp)
target_include_directories(slimo_simulation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_simulation PUBLIC slimo_design slimo_plant_models slimo_firmware Eigen3::Eigen
                                              nlohmann_json::nlohmann_json fmt::fmt
                                       PRIVATE slimo_warnings)

# CAN on the host: the protocol definition's reader and table generator, the DBC writer,
# the buses and the candump log format.
add_library(slimo_can
  can/protocol_source.cpp
  can/dbc_writer.cpp
  can/candump_log.cpp
  can/can_bus.cpp
  can/controller_node.cpp
  can/bus_link.cpp
  can/can_sil.cpp
  can/replay.cpp
  can/bus_factory.cpp
  can/udp_bus.cpp
  can/socketcan_bus.cpp
  can/slcan_bus.cpp
  can/can_interface.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
target_include_directories(slimo_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_can PUBLIC slimo_parameters slimo_simulation slimo_firmware
                                       nlohmann_json::nlohmann_json
                                PRIVATE fmt::fmt msgpackc-cxx PkgConfig::LIBSOCKETCAN slimo_warnings)
target_compile_definitions(slimo_can PRIVATE MSGPACK_NO_BOOST)

# Processor in the loop: the firmware image in QEMU against the host plant, over SLCAN.
add_library(slimo_pil
  pil/qemu_target.cpp
  pil/pil_run.cpp)
target_include_directories(slimo_pil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_pil PUBLIC slimo_can slimo_simulation PRIVATE fmt::fmt slimo_warnings)

# The command-line tool: build/bin/slimo.
add_library(slimo_cli
  cli/plant_options.cpp
  cli/design_options.cpp
  cli/design_command.cpp
  cli/sil_command.cpp
  cli/params_command.cpp
  cli/sweep_options.cpp
  cli/sweep_command.cpp
  cli/can_command.cpp
  cli/replay_command.cpp
  cli/controller_command.cpp)
target_include_directories(slimo_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_cli PUBLIC slimo_parameters slimo_simulation slimo_can slimo_pil CLI11::CLI11
                                PRIVATE fmt::fmt slimo_warnings)

add_executable(slimo cli/main.cpp)
target_link_libraries(slimo PRIVATE slimo_cli slimo_warnings)

# Regenerates the committed protocol files from firmware/protocol/protocol.toml: the tables,
# then (after a rebuild with them) the DBC. A test fails when they are out of date.
set(PROTOCOL_DIR ${PROJECT_SOURCE_DIR}/firmware/protocol)
add_custom_target(protocol
  COMMAND ${CMAKE_COMMAND} -DSLIMO=$<TARGET_FILE:slimo> -DARGS=can|tables|${PROTOCOL_DIR}/protocol.toml
          -DOUT=${PROTOCOL_DIR}/protocol_tables.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/can/write_output.cmake
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target slimo
  COMMAND ${CMAKE_COMMAND} -DSLIMO=$<TARGET_FILE:slimo> -DARGS=can|dbc
          -DOUT=${PROTOCOL_DIR}/slimo.dbc -P ${CMAKE_CURRENT_SOURCE_DIR}/can/write_output.cmake
  DEPENDS slimo
  COMMENT "Regenerating firmware/protocol/protocol_tables.hpp and slimo.dbc"
  VERBATIM)
