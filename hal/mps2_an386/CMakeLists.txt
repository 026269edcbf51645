# The board mps2_an386 (Cortex-M4F; the root CMakeLists.txt includes it when SLIMO_BOARD is
# mps2_an386): its drive firmware images, each the firmware library with this board's startup,
# timers, link and one main loop, linked with mps2_an386.ld. Besides the .elf an image's build
# writes the .bin, .hex, map file and a size report, and fails when the image links what the
# firmware must not use (heap, exceptions, printf).
set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
set(BOARD_SOURCES startup.cpp control_tick.cpp retained_storage.cpp)

function(slimo_board_image image main_loop)
  add_executable(${image} ${main_loop} ${BOARD_SOURCES})
  set_target_properties(${image} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${LINKER_SCRIPT})
  target_link_libraries(${image} PRIVATE slimo_firmware)
  target_include_directories(${image} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${image} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Wfloat-conversion -Werror)
  # nosys: the system calls newlib-nano could want link to libnosys's empty versions; the check
  # below proves none of them (nor malloc) is linked in.
  target_link_options(${image} PRIVATE
    -T${LINKER_SCRIPT} -nostartfiles --specs=nosys.specs
    -Wl,-Map=$<TARGET_FILE_DIR:${image}>/${image}.map -Wl,--print-memory-usage)
  add_custom_command(TARGET ${image} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${image}> $<TARGET_FILE_DIR:${image}>/${image}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${image}> $<TARGET_FILE_DIR:${image}>/${image}.hex
    COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:${image}> -DMAP=$<TARGET_FILE_DIR:${image}>/${image}.map
            -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE}
            -DREPORT=$<TARGET_FILE_DIR:${image}>/${image}.size.json
            -P ${CMAKE_CURRENT_SOURCE_DIR}/image_check.cmake
    COMMENT "Image formats, size report and link checks of ${image}"
    VERBATIM)
endfunction()

# The SIL-bridge image: the plant's samples pace the step (slimo pil, slimo plant).
slimo_board_image(slimo-mps2-an386 sil_bridge_main.cpp)
# The plain drive image: the drive's CAN node on the board's own T_E tick, as a real board.
slimo_board_image(slimo-mps2-an386-drive drive_main.cpp)
# The plain drive on an emulated rigid axis (emulated_axis.hpp): tests of a drive on its own
# axis (tests/target).
slimo_board_image(slimo-mps2-an386-emulated-axis emulated_axis_main.cpp)

# A test image for the fault handlers (tests/target): the same startup code, a main that
# faults once and reports the record after the reset.
add_executable(slimo-mps2-an386-fault-probe fault_probe.cpp startup.cpp control_tick.cpp)
set_target_properties(slimo-mps2-an386-fault-probe PROPERTIES SUFFIX ".elf")
target_include_directories(slimo-mps2-an386-fault-probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(slimo-mps2-an386-fault-probe PRIVATE -T${LINKER_SCRIPT} -nostartfiles
                    --specs=nosys.specs)
