# cmake -DSOURCE=<repo> -DBUILD=<dir> -P build_image.cmake: configures and builds the
# Cortex-M4F image with the cross toolchain (the `cortex-m4f` preset's build, into BUILD).
# The image's own post-build step runs the link checks and writes the size report.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BUILD}
                        --toolchain ${SOURCE}/toolchain/arm-none-eabi-cortex-m4f.cmake
                        -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "configuring the Cortex-M4F build failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD} -j2 RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "building the Cortex-M4F image failed")
endif()
