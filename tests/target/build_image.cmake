# cmake -DSOURCE=<repo> -DBUILD=<dir> [-DBOARD=<board>] -P build_image.cmake: configures and
# builds a board's Cortex-M4F images with the cross toolchain (the `cortex-m4f` preset's build
# for the default mps2_an386, the `odrive-v3` preset's for odrive_v3, into BUILD). Each
# image's own post-build step runs the link checks and writes the size report.
if(NOT BOARD)
  set(BOARD mps2_an386)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BUILD}
                        --toolchain ${SOURCE}/toolchain/arm-none-eabi-cortex-m4f.cmake
                        -DCMAKE_BUILD_TYPE=Release -DSLIMO_BOARD=${BOARD}
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "configuring the Cortex-M4F build failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD} -j2 RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "building the Cortex-M4F image failed")
endif()
