# The drive firmware image for the mps2-an386 (Cortex-M4F): the firmware library, this
# board's startup, timers, UART and main, linked with mps2_an386.ld. Besides the .elf it
# writes the .bin, .hex, map file and a size report, and fails the build when the image
# links what the firmware must not use (heap, exceptions, printf).
set(IMAGE slimo-mps2-an386)
add_executable(${IMAGE}
  main.cpp
  startup.cpp
  control_tick.cpp
  retained_storage.cpp)
set_target_properties(${IMAGE} PROPERTIES SUFFIX ".elf")
target_link_libraries(${IMAGE} PRIVATE slimo_firmware)
target_include_directories(${IMAGE} PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(${IMAGE} PRIVATE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Wfloat-conversion -Werror)
set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
# nosys: the system calls newlib-nano could want link to libnosys's empty versions; the check below
# proves none of them (nor malloc) is linked in.
target_link_options(${IMAGE} PRIVATE
  -T${LINKER_SCRIPT} -nostartfiles --specs=nosys.specs
  -Wl,-Map=$<TARGET_FILE_DIR:${IMAGE}>/${IMAGE}.map -Wl,--print-memory-usage)
set_target_properties(${IMAGE} PROPERTIES LINK_DEPENDS ${LINKER_SCRIPT})

add_custom_command(TARGET ${IMAGE} POST_BUILD
  COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${IMAGE}> $<TARGET_FILE_DIR:${IMAGE}>/${IMAGE}.bin
  COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${IMAGE}> $<TARGET_FILE_DIR:${IMAGE}>/${IMAGE}.hex
  COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:${IMAGE}> -DMAP=$<TARGET_FILE_DIR:${IMAGE}>/${IMAGE}.map
          -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE}
          -DREPORT=$<TARGET_FILE_DIR:${IMAGE}>/${IMAGE}.size.json
          -P ${CMAKE_CURRENT_SOURCE_DIR}/image_check.cmake
  COMMENT "Image formats, size report and link checks of ${IMAGE}"
  VERBATIM)

# A test image for the fault handlers (tests/target): the same startup code, a main that
# faults once and reports the record after the reset.
add_executable(slimo-mps2-an386-fault-probe fault_probe.cpp startup.cpp control_tick.cpp)
set_target_properties(slimo-mps2-an386-fault-probe PROPERTIES SUFFIX ".elf")
target_include_directories(slimo-mps2-an386-fault-probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(slimo-mps2-an386-fault-probe PRIVATE -T${LINKER_SCRIPT} -nostartfiles
                    --specs=nosys.specs)
