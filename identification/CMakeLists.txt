# Identification of an unknown axis from an experiment its drive ran (issue 17): the record of
# the drive's samples and the fit of the plant's mechanics.
add_library(slimo_identification
  current_model.cpp
  experiment_record.cpp
  experiment_replicas.cpp
  frequency_response.cpp
  identification_plot.cpp
  logged_experiment.cpp
  rigid_identification.cpp
  twist_oscillator.cpp
  two_mass_identification.cpp)
target_include_directories(slimo_identification PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_identification PUBLIC slimo_sil slimo_can Eigen3::Eigen
                                           PRIVATE fmt::fmt-header-only slimo_warnings)
