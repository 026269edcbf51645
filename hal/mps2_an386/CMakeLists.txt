# The board mps2_an386 (Cortex-M4F; the root CMakeLists.txt includes it when SLIMO_BOARD is
# mps2_an386): its drive firmware images (hal/cortex_m/board_image.cmake), linked with
# mps2_an386.ld.
set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
set(BOARD_SOURCES vectors.cpp control_tick.cpp)
include(${PROJECT_SOURCE_DIR}/hal/cortex_m/board_image.cmake)

# The SIL-bridge image: the plant's samples pace the step (slimo pil, slimo plant).
slimo_board_image(slimo-mps2-an386 sil_bridge_main.cpp)
# The plain drive image: the drive's CAN node on the board's own T_E tick, as a real board.
slimo_board_image(slimo-mps2-an386-drive drive_main.cpp)
# The plain drive on an emulated rigid axis (emulated_axis.hpp): tests of a drive on its own
# axis (tests/target).
slimo_board_image(slimo-mps2-an386-emulated-axis emulated_axis_main.cpp)

# A test image for the fault handlers (tests/target): the same startup code, a main that
# faults once and reports the record after the reset.
add_executable(slimo-mps2-an386-fault-probe fault_probe.cpp ${BOARD_SOURCES}
                                            ${PROJECT_SOURCE_DIR}/hal/cortex_m/startup.cpp)
set_target_properties(slimo-mps2-an386-fault-probe PROPERTIES SUFFIX ".elf")
target_include_directories(slimo-mps2-an386-fault-probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(slimo-mps2-an386-fault-probe PRIVATE -T${LINKER_SCRIPT} -nostartfiles
                    --specs=nosys.specs)
