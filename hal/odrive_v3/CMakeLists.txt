# The board odrive_v3 (ODrive v3.x: STM32F405RG, Cortex-M4F; the root CMakeLists.txt includes
# it when SLIMO_BOARD is odrive_v3, as the `odrive-v3` preset sets): its images
# (hal/cortex_m/board_image.cmake), linked with odrive_v3.ld.
set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/odrive_v3.ld)
set(BOARD_SOURCES vectors.cpp control_tick.cpp bxcan.cpp quadrature_encoder.cpp
                  independent_watchdog.cpp flash_storage.cpp drv8301.cpp bridge_pwm.cpp
                  injected_adc.cpp clock_tree.cpp gpio.cpp)
include(${PROJECT_SOURCE_DIR}/hal/cortex_m/board_image.cmake)

# The drive image, to flash to the board (docs/odrive_v3_bring_up.md): axis M0 with a DC motor
# between phases B and C. Its settings (axis_settings.hpp) are the board build's, checked here
# and again by the compiler.
set(SLIMO_ODRIVE_CURRENT_RATE_HZ 40000 CACHE STRING "the digital current loop's sampling rate [Hz], 5000..100000")
set(SLIMO_ODRIVE_DEAD_TIME_S 500e-9 CACHE STRING "TIM1's dead time [s], 50e-9..5e-6")
set(SLIMO_ODRIVE_SHUNT_GAIN 40 CACHE STRING "the DRV8301's shunt amplifier gain [V/V]: 10, 20, 40 or 80")
set(SLIMO_ODRIVE_SHUNT_OHM 0.0005 CACHE STRING "the board's shunt [ohm] (v3.5, v3.6: 0.0005)")
set(SLIMO_ODRIVE_CURRENT_BASE_A 10 CACHE STRING "the per-unit current base [A]: the motor's rated current")
set(SLIMO_ODRIVE_DELTA_SH 0.1 CACHE STRING "the digital loop's hysteresis half-width (per-unit), 0..1")
set(SLIMO_ODRIVE_PWM_DUTY 0 CACHE STRING "0: the digital loop forces the bridge; in (0, 1): it selects the duty (1 +- d) / 2 of a fixed-frequency PWM (the thesis bench's 0.96)")
set(SLIMO_ODRIVE_DAC_FULL_SCALE 1.25 CACHE STRING "w_1 (per-unit) at the DAC's upper rail in the external-loop image, 0..16")
foreach(setting SLIMO_ODRIVE_CURRENT_RATE_HZ SLIMO_ODRIVE_DEAD_TIME_S SLIMO_ODRIVE_SHUNT_GAIN
                SLIMO_ODRIVE_SHUNT_OHM SLIMO_ODRIVE_CURRENT_BASE_A SLIMO_ODRIVE_DELTA_SH
                SLIMO_ODRIVE_PWM_DUTY SLIMO_ODRIVE_DAC_FULL_SCALE)
  if(NOT "${${setting}}" MATCHES "^[0-9]+(\\.[0-9]*)?([eE][-+]?[0-9]+)?$")
    message(FATAL_ERROR "${setting} = '${${setting}}' is not a positive number")
  endif()
endforeach()
if(NOT SLIMO_ODRIVE_SHUNT_GAIN MATCHES "^(10|20|40|80)$")
  message(FATAL_ERROR "SLIMO_ODRIVE_SHUNT_GAIN = ${SLIMO_ODRIVE_SHUNT_GAIN}: the DRV8301 has 10, 20, 40 or 80 V/V")
endif()
slimo_board_image(slimo-odrive-v3 "drive_main.cpp;can_interrupts.cpp")
foreach(setting SLIMO_ODRIVE_CURRENT_RATE_HZ SLIMO_ODRIVE_DEAD_TIME_S SLIMO_ODRIVE_SHUNT_GAIN
                SLIMO_ODRIVE_SHUNT_OHM SLIMO_ODRIVE_CURRENT_BASE_A SLIMO_ODRIVE_DELTA_SH
                SLIMO_ODRIVE_PWM_DUTY)
  target_compile_definitions(slimo-odrive-v3 PRIVATE ${setting}=${${setting}})
endforeach()

# The second configuration (external_loop.hpp): the board as the controller of an external
# analog current loop, w_1 on its DAC; the board's own power stage off.
slimo_board_image(slimo-odrive-v3-external-loop "external_loop_main.cpp;can_interrupts.cpp")
target_compile_definitions(slimo-odrive-v3-external-loop PRIVATE
                           SLIMO_ODRIVE_DAC_FULL_SCALE=${SLIMO_ODRIVE_DAC_FULL_SCALE})

# The netduinoplus2 variant: the same code on QEMU's STM32F405 (`slimo pil --machine
# netduinoplus2`), with the peripherals QEMU lacks behind the HAL (clocks.hpp).
slimo_board_image(slimo-odrive-v3-netduinoplus2 sil_bridge_main.cpp)
target_compile_definitions(slimo-odrive-v3-netduinoplus2 PRIVATE SLIMO_ODRIVE_NETDUINOPLUS2)

# A test image (tests/target): the fast current interrupt's cost, measured on QEMU's STM32F405.
slimo_board_image(slimo-odrive-v3-fast-loop-probe fast_loop_probe.cpp)
target_compile_definitions(slimo-odrive-v3-fast-loop-probe PRIVATE SLIMO_ODRIVE_NETDUINOPLUS2)

# Flashing the drive image (docs/odrive_v3_bring_up.md): `cmake --build --preset odrive-v3
# --target flash` through OpenOCD and an ST-Link on the board's SWD header (program, verify,
# reset), or `--target flash-dfu` through dfu-util with the board in the STM32's USB DFU boot
# loader (DIP switch to DFU, then reset): the raw image at the flash's start, then leave.
# Either fails, saying why, when no probe or board is attached.
find_program(SLIMO_OPENOCD openocd)
find_program(SLIMO_DFU_UTIL dfu-util)
set(SLIMO_OPENOCD_INTERFACE interface/stlink.cfg CACHE STRING "OpenOCD's adapter configuration for `flash`")
# Which drive image the targets write: the digital current loop on the board's power stage, or
# the second configuration (an external analog current loop on the DAC).
set(SLIMO_ODRIVE_FLASH_IMAGE slimo-odrive-v3 CACHE STRING
    "the image `flash` and `flash-dfu` write: slimo-odrive-v3 or slimo-odrive-v3-external-loop")
if(NOT SLIMO_ODRIVE_FLASH_IMAGE MATCHES "^slimo-odrive-v3(-external-loop)?$")
  message(FATAL_ERROR "SLIMO_ODRIVE_FLASH_IMAGE = '${SLIMO_ODRIVE_FLASH_IMAGE}': slimo-odrive-v3 or slimo-odrive-v3-external-loop")
endif()
set(image ${SLIMO_ODRIVE_FLASH_IMAGE})
# A flashing target: `tool` with its arguments, or, when it is not installed, a failure saying so.
function(slimo_flash_target name tool program)
  if(tool)
    set(command ${tool} ${ARGN})
  else()
    set(command ${CMAKE_COMMAND} -E echo "${program} is not installed: run toolchain/setup.sh"
        COMMAND ${CMAKE_COMMAND} -E false)
  endif()
  add_custom_target(${name} COMMAND ${command} DEPENDS ${image}
    COMMENT "Flashing ${image} through ${program}" VERBATIM)
endfunction()
slimo_flash_target(flash "${SLIMO_OPENOCD}" openocd
  -f ${SLIMO_OPENOCD_INTERFACE} -f target/stm32f4x.cfg
  -c "program $<TARGET_FILE:${image}> verify reset exit")
slimo_flash_target(flash-dfu "${SLIMO_DFU_UTIL}" dfu-util
  -d 0483:df11 -a 0 -s 0x08000000:leave -D $<TARGET_FILE_DIR:${image}>/${image}.bin)
