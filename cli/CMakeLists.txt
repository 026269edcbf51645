# The command-line tool, build/bin/slimo: text becomes typed requests here, and only here.
add_library(slimo_cli
  command_errors.cpp
  numbers.cpp
  design_text.cpp
  plant_options.cpp
  design_options.cpp
  design_command.cpp
  simulation_options.cpp
  sil_command.cpp
  params_command.cpp
  sweep_options.cpp
  sweep_command.cpp
  campaign_command.cpp
  identification_run.cpp
  drive_experiment.cpp
  drive_session.cpp
  drive_step.cpp
  identify_command.cpp
  commission_command.cpp
  can_command.cpp
  replay_command.cpp
  decode_command.cpp
  monitor_command.cpp
  controller_command.cpp
  commands.cpp
  completion_command.cpp)
target_include_directories(slimo_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_cli PUBLIC slimo_parameters slimo_sil slimo_campaign slimo_can slimo_pil slimo_identification CLI11::CLI11
                                PRIVATE fmt::fmt-header-only nlohmann_json::nlohmann_json slimo_plot slimo_warnings)

# The text of `slimo --version`, remade at every build with the sources' git revision; only
# the executable holds it, so that a new commit relinks slimo and nothing else.
set(version_info_cpp ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp)
add_custom_target(slimo_version_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${version_info_cpp}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${PROJECT_SOURCE_DIR}/cmake/version_info.cmake
  BYPRODUCTS ${version_info_cpp}
  COMMENT "The version text of slimo --version"
  VERBATIM)

add_executable(slimo main.cpp version.cpp ${version_info_cpp})
add_dependencies(slimo slimo_version_info)
target_include_directories(slimo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo PRIVATE slimo_cli fmt::fmt-header-only slimo_warnings)
if(SLIMO_STATIC_RUNTIME)
  target_link_options(slimo PRIVATE -static-libstdc++ -static-libgcc)
endif()
