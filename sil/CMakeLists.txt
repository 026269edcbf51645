# The SIL: plant and analog current loop on the exact trajectory, the firmware in lockstep,
# directly or over a CAN bus (bus_link, can_sil); metrics and outputs.
add_library(slimo_sil
  simulation_types.cpp
  hysteresis_current_loop.cpp
  controller_link.cpp
  hybrid_simulation.cpp
  continuous_simulation.cpp
  metrics.cpp
  run_bounds.cpp
  sil_outputs.cpp
  output_units.cpp
  time_optimal_run.cpp
  bus_link.cpp
  can_sil.cpp)
target_include_directories(slimo_sil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_sil PUBLIC slimo_design slimo_plant_models slimo_firmware slimo_can
                                       slimo_parameters slimo_io Eigen3::Eigen
                                       nlohmann_json::nlohmann_json fmt::fmt-header-only
                                PRIVATE slimo_plot slimo_warnings)

# Processor in the loop: the firmware image in QEMU against the host plant, over SLCAN.
add_library(slimo_pil
  pil/qemu_target.cpp
  pil/pil_run.cpp)
target_include_directories(slimo_pil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_pil PUBLIC slimo_sil PRIVATE fmt::fmt-header-only slimo_warnings)
