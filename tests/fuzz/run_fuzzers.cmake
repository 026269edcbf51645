# ctest: builds the libFuzzer targets with clang in BUILD and runs each for SECONDS, the
# drive's from the set SLIMO makes.
# A missing clang or libFuzzer runtime fails the test with its reason.
find_program(CLANGXX clang++)
if(NOT CLANGXX)
  message(FATAL_ERROR "clang++ not found: toolchain/setup.sh installs clang and libclang-rt-14-dev")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/fuzz -B ${BUILD}
                        -DCMAKE_CXX_COMPILER=${CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "configuring the fuzz targets failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD} -j2 RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "building the fuzz targets failed (libFuzzer runtime: libclang-rt-14-dev)")
endif()
# The drive starts from the thesis bench's set, made by the slimo under test.
execute_process(COMMAND ${SLIMO} design --params-out ${BUILD}/start.toml OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND ${SLIMO} params ${BUILD}/start.toml --out ${BUILD}/start.bin
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cannot make the fuzzers' starting parameter set")
endif()
set(ENV{SLIMO_FUZZ_PARAMS} ${BUILD}/start.bin)
foreach(target fuzz_drive_frames fuzz_candump_line fuzz_slcan_decoder)
  file(MAKE_DIRECTORY ${BUILD}/corpus_${target})
  execute_process(COMMAND ${BUILD}/${target} -max_total_time=${SECONDS} -seed=1
                          -print_final_stats=1 ${BUILD}/corpus_${target}
                  RESULT_VARIABLE status ERROR_VARIABLE log)
  string(REGEX MATCH "stat::number_of_executed_units: [0-9]+" runs "${log}")
  message(STATUS "${target}: ${runs}")
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${target} found a failure:\n${log}")
  endif()
endforeach()
