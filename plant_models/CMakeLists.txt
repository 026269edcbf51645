add_library(slimo_plant_models
  plant_parameters.cpp
  datasheet_motor.cpp
  linear_models.cpp
  exact_propagation.cpp
  transition_cache.cpp
  dry_friction.cpp
  switched_plant.cpp
  rigid_motor_plant.cpp
  two_mass_plant.cpp
  per_unit_bases.cpp)
target_include_directories(slimo_plant_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_plant_models PUBLIC Eigen3::Eigen PRIVATE fmt::fmt-header-only slimo_warnings)
