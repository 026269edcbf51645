# cmake -DBUILD=<odrive-v3 build> -DSOURCE=<repo> -DNM=nm -DOBJCOPY=objcopy -DCXX=g++
#       -DARM_CXX=arm-none-eabi-g++ -P check_odrive_image.cmake
# The ODrive v3 drive images as they will be flashed: the digital-loop image's interrupt
# vectors 18, 19 and 20 are the drive's handlers (the fast current interrupt, the CAN
# wake-ups), not the weak "unexpected" ones the QEMU images keep, and the external-loop image's
# 19 and 20; and the board settings a build takes are checked: a gain the
# DRV8301 does not have or a value that is not a number refused when configuring, a value out
# of its range refused by the compiler, with the setting's name.
function(vector_of elf irq out)
  set(table ${BUILD}/vectors-${irq}.bin)
  execute_process(COMMAND ${OBJCOPY} -O binary -j .vectors ${elf} ${table} RESULT_VARIABLE s)
  if(NOT s EQUAL 0)
    message(FATAL_ERROR "${OBJCOPY} ${elf} failed")
  endif()
  math(EXPR offset "(16 + ${irq}) * 4")
  file(READ ${table} word OFFSET ${offset} LIMIT 4 HEX)  # little-endian bytes
  file(REMOVE ${table})
  string(SUBSTRING ${word} 6 2 b3)
  string(SUBSTRING ${word} 4 2 b2)
  string(SUBSTRING ${word} 2 2 b1)
  string(SUBSTRING ${word} 0 2 b0)
  math(EXPR address "0x${b3}${b2}${b1}${b0} & ~1" OUTPUT_FORMAT HEXADECIMAL)
  set(${out} ${address} PARENT_SCOPE)
endfunction()

function(symbol_of elf name out kind_out)
  execute_process(COMMAND ${NM} ${elf} OUTPUT_VARIABLE symbols)
  if(NOT symbols MATCHES "([0-9a-f]+) ([TW]) ${name}\n")
    message(FATAL_ERROR "${elf} has no ${name}")
  endif()
  math(EXPR address "0x${CMAKE_MATCH_1}" OUTPUT_FORMAT HEXADECIMAL)
  set(${out} ${address} PARENT_SCOPE)
  set(${kind_out} ${CMAKE_MATCH_2} PARENT_SCOPE)
endfunction()

# `elf`'s vector of each "IRQ:handler" is that handler, defined (not the weak default).
function(expect_own_handlers elf label)
  foreach(pair ${ARGN})
    string(REGEX REPLACE ":.*" "" irq "${pair}")
    string(REGEX REPLACE ".*:" "" name "${pair}")
    vector_of(${elf} ${irq} vector)
    symbol_of(${elf} ${name} address kind)
    if(NOT kind STREQUAL "T" OR NOT vector STREQUAL address)
      message(FATAL_ERROR "the ${label}'s IRQ ${irq} is ${vector}, its ${name} ${address} (${kind})")
    endif()
  endforeach()
endfunction()

# `elf` keeps the weak default of each handler named: it has no such interrupt.
function(expect_weak_handlers elf label)
  foreach(name ${ARGN})
    symbol_of(${elf} ${name} address kind)
    if(NOT kind STREQUAL "W")
      message(FATAL_ERROR "the ${label} defines ${name}: it has no such interrupt")
    endif()
  endforeach()
endfunction()

set(bin ${BUILD}/bin)
expect_own_handlers(${bin}/slimo-odrive-v3.elf "drive image"
                    8:exti2_handler 18:adc_handler 19:can1_tx_handler 20:can1_rx0_handler)
expect_weak_handlers(${bin}/slimo-odrive-v3-netduinoplus2.elf "netduinoplus2 image"
                     exti2_handler adc_handler can1_tx_handler can1_rx0_handler)
# The external-loop image: its CAN vectors the drive's handlers; no fast interrupt.
expect_own_handlers(${bin}/slimo-odrive-v3-external-loop.elf "external-loop image"
                    19:can1_tx_handler 20:can1_rx0_handler)
expect_weak_handlers(${bin}/slimo-odrive-v3-external-loop.elf "external-loop image" adc_handler
                     exti2_handler)

# Configuring: refusals with the setting's name.
foreach(bad "SLIMO_ODRIVE_SHUNT_GAIN=30;the DRV8301 has 10, 20, 40 or 80"
            "SLIMO_ODRIVE_CURRENT_BASE_A=ten;is not a positive number"
            "SLIMO_ODRIVE_DAC_FULL_SCALE=-1;is not a positive number")
  list(GET bad 0 setting)
  list(GET bad 1 expected)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BUILD}-refused
                          --toolchain ${SOURCE}/toolchain/arm-none-eabi-cortex-m4f.cmake
                          -DSLIMO_BOARD=odrive_v3 -D${setting}
                  RESULT_VARIABLE s OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(s EQUAL 0 OR NOT "${out}${err}" MATCHES "${expected}")
    message(FATAL_ERROR "-D${setting} was not refused as it should be:\n${out}${err}")
  endif()
  file(REMOVE_RECURSE ${BUILD}-refused)
endforeach()

# Compiling: a value out of range names itself; the defaults compile.
foreach(bad "SLIMO_ODRIVE_CURRENT_RATE_HZ=200000" "SLIMO_ODRIVE_DELTA_SH=1.5"
            "SLIMO_ODRIVE_DEAD_TIME_S=1e-3" "SLIMO_ODRIVE_DAC_FULL_SCALE=20"
            "SLIMO_ODRIVE_PWM_DUTY=1" "SLIMO_ODRIVE_PWM_DUTY=0.99")
  string(REGEX REPLACE "=.*" "" name "${bad}")
  execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only -I${SOURCE} -D${bad} -x c++
                          ${SOURCE}/hal/odrive_v3/axis_settings.hpp
                  RESULT_VARIABLE s ERROR_VARIABLE err)
  if(s EQUAL 0 OR NOT err MATCHES "${name} must ")
    message(FATAL_ERROR "-D${bad} compiled, or without naming the setting:\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only -I${SOURCE} -x c++
                        ${SOURCE}/hal/odrive_v3/axis_settings.hpp RESULT_VARIABLE s ERROR_VARIABLE err)
if(NOT s EQUAL 0)
  message(FATAL_ERROR "the default board settings do not compile:\n${err}")
endif()
# The fixed-frequency build (the PWM's fast interrupt, not the preset's): its drive image
# compiles for the target.
execute_process(COMMAND ${ARM_CXX} -std=c++20 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard
                        -mfpu=fpv4-sp-d16 -fno-exceptions -fno-rtti -fsyntax-only -Wall -Werror
                        -I${SOURCE} -DSLIMO_ODRIVE_PWM_DUTY=0.96
                        ${SOURCE}/hal/odrive_v3/drive_main.cpp
                RESULT_VARIABLE s ERROR_VARIABLE err)
if(NOT s EQUAL 0)
  message(FATAL_ERROR "the drive image with SLIMO_ODRIVE_PWM_DUTY=0.96 does not compile:\n${err}")
endif()
message(STATUS "the drive image's vectors are its handlers; bad board settings are refused")
