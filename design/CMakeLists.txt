# Design library: host-only numerics that dimension the controller (thesis ch. 1-6).
add_library(slimo_design
  polynomial.cpp
  pole_placement.cpp
  zero_order_hold.cpp
  controller_structure.cpp
  reference_gain.cpp
  controller_design.cpp
  speed_limit_segments.cpp
  time_optimal_bound.cpp
  design_analysis.cpp
  default_poles.cpp
  design_report.cpp
  design_units.cpp
  sensitivity_sweep.cpp
  sweep_table.cpp
  root_locus_plot.cpp)
target_include_directories(slimo_design PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_design PUBLIC slimo_plant_models slimo_io Eigen3::Eigen fmt::fmt-header-only
                                          nlohmann_json::nlohmann_json
                                   PRIVATE slimo_plot slimo_warnings)
