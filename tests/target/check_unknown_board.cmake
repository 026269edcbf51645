# cmake -DSOURCE=<repo> -DBUILD=<dir> -P check_unknown_board.cmake
# Configures the cross build with a board that has no folder under hal/: the configure must
# fail and list the boards there are (mps2_an386 among them).
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BUILD}
                        --toolchain ${SOURCE}/toolchain/arm-none-eabi-cortex-m4f.cmake
                        -DSLIMO_BOARD=no_such_board
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(status EQUAL 0)
  message(FATAL_ERROR "the cross build configured with SLIMO_BOARD=no_such_board")
endif()
foreach(expected "SLIMO_BOARD=no_such_board is not a board" "mps2_an386")
  string(FIND "${err}" "${expected}" at)
  if(at LESS 0)
    message(FATAL_ERROR "the configure failed without saying \"${expected}\": ${err}")
  endif()
endforeach()
message(STATUS "an unknown board is refused")
