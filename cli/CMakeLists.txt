# The command-line tool, build/bin/slimo: text becomes typed requests here, and only here.
add_library(slimo_cli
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
  can_command.cpp
  replay_command.cpp
  controller_command.cpp)
target_include_directories(slimo_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_cli PUBLIC slimo_parameters slimo_sil slimo_can slimo_pil CLI11::CLI11
                                PRIVATE fmt::fmt slimo_warnings)

add_executable(slimo main.cpp)
target_link_libraries(slimo PRIVATE slimo_cli slimo_warnings)
