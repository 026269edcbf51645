# A board's firmware images (include()d by hal/<board>/CMakeLists.txt, which sets
# LINKER_SCRIPT and BOARD_SOURCES first): each image is the firmware library with the
# board's sources and one main loop, linked with the board's script. Besides the .elf an
# image's build writes the .bin, .hex, map file and a size report, and fails when the image
# links what the firmware must not use (heap, exceptions, printf): image_check.cmake.
set(SLIMO_IMAGE_CHECK ${CMAKE_CURRENT_LIST_DIR}/image_check.cmake)
set(SLIMO_CORTEX_M_SOURCES ${CMAKE_CURRENT_LIST_DIR}/startup.cpp
                           ${CMAKE_CURRENT_LIST_DIR}/retained_storage.cpp)

function(slimo_board_image image main_loop)
  add_executable(${image} ${main_loop} ${BOARD_SOURCES} ${SLIMO_CORTEX_M_SOURCES})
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
            -P ${SLIMO_IMAGE_CHECK}
    COMMENT "Image formats, size report and link checks of ${image}"
    VERBATIM)
endfunction()
