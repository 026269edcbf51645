# The strict TOML reader (file, line and key in every error), alone: the protocol
# generator in can/ reads its definition with it.
add_library(slimo_toml_reader toml_reader.cpp)
target_include_directories(slimo_toml_reader PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_toml_reader PUBLIC slimo_toml
                                        PRIVATE slimo_io fmt::fmt-header-only slimo_warnings)

# Host parameter, plant and scenario files (TOML) and the firmware parameter set they make.
add_library(slimo_parameters
  parameter_file.cpp
  plant_file.cpp
  experiment_file.cpp
  firmware_parameters.cpp
  current_loop_choice.cpp
  scenario_file.cpp)
target_include_directories(slimo_parameters PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_parameters PUBLIC slimo_toml_reader slimo_design slimo_firmware slimo_io
                                       PRIVATE fmt::fmt-header-only slimo_warnings)
