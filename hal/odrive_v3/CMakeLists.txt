# The board odrive_v3 (ODrive v3.x: STM32F405RG, Cortex-M4F; the root CMakeLists.txt includes
# it when SLIMO_BOARD is odrive_v3, as the `odrive-v3` preset sets): its images
# (hal/cortex_m/board_image.cmake), linked with odrive_v3.ld.
set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/odrive_v3.ld)
set(BOARD_SOURCES vectors.cpp control_tick.cpp bxcan.cpp quadrature_encoder.cpp
                  independent_watchdog.cpp flash_storage.cpp drv8301.cpp bridge_pwm.cpp
                  injected_adc.cpp clock_tree.cpp gpio.cpp)
include(${PROJECT_SOURCE_DIR}/hal/cortex_m/board_image.cmake)

# The netduinoplus2 variant: the same code on QEMU's STM32F405 (`slimo pil --machine
# netduinoplus2`), with the peripherals QEMU lacks behind the HAL (clocks.hpp).
slimo_board_image(slimo-odrive-v3-netduinoplus2 sil_bridge_main.cpp)
target_compile_definitions(slimo-odrive-v3-netduinoplus2 PRIVATE SLIMO_ODRIVE_NETDUINOPLUS2)

# A test image (tests/target): the fast current interrupt's cost, measured on QEMU's STM32F405.
slimo_board_image(slimo-odrive-v3-fast-loop-probe fast_loop_probe.cpp)
target_compile_definitions(slimo-odrive-v3-fast-loop-probe PRIVATE SLIMO_ODRIVE_NETDUINOPLUS2)
