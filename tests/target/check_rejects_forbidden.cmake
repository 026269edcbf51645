# cmake -DSOURCE=<repo> -DBUILD=<dir> -DCXX=arm-none-eabi-g++ -DNM=.. -DSIZE=.. -P ...
# Builds forbidden_probe.cpp for the Cortex-M4F and runs the image check on it: the check
# must fail and name malloc and printf. (A check that passes everything is no check.)
file(MAKE_DIRECTORY ${BUILD})
set(ELF ${BUILD}/forbidden_probe.elf)
execute_process(COMMAND ${CXX} -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
                        -O2 --specs=nano.specs --specs=nosys.specs
                        ${SOURCE}/tests/target/forbidden_probe.cpp -o ${ELF}
                        -Wl,-Map=${BUILD}/forbidden_probe.map
                RESULT_VARIABLE status ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cannot build the probe: ${errors}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DELF=${ELF} -DMAP=${BUILD}/forbidden_probe.map
                        -DNM=${NM} -DSIZE=${SIZE} -DREPORT=${BUILD}/forbidden_probe.json
                        -P ${SOURCE}/hal/cortex_m/image_check.cmake
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(status EQUAL 0)
  message(FATAL_ERROR "the image check accepted an image that links malloc and printf")
endif()
foreach(name malloc printf)
  if(NOT err MATCHES "${name}")
    message(FATAL_ERROR "the image check failed without naming ${name}: ${err}")
  endif()
endforeach()
message(STATUS "the image check refuses the probe: ${err}")
