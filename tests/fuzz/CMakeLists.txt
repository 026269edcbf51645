# libFuzzer targets (clang from Debian), built apart from the main (g++) build by
# tests/fuzz/run_fuzzers.cmake, which ctest runs for a bounded time.
cmake_minimum_required(VERSION 3.25)
project(slimo_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(SLIMO_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(fmt REQUIRED)

set(FUZZ_FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
file(GLOB FIRMWARE_SOURCES ${SLIMO_SOURCE_DIR}/firmware/*.cpp
                           ${SLIMO_SOURCE_DIR}/firmware/protocol/*.cpp)

function(fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${SLIMO_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${FUZZ_FLAGS})
endfunction()

# Frames from the bus into the drive: the codec and the drive's CAN node, with its state.
fuzz_target(fuzz_drive_frames fuzz_drive_frames.cpp ${FIRMWARE_SOURCES})
# Lines of a candump log: the parser, and write-then-read of what it accepts.
fuzz_target(fuzz_candump_line fuzz_candump_line.cpp ${SLIMO_SOURCE_DIR}/can/candump_log.cpp)
target_link_libraries(fuzz_candump_line PRIVATE fmt::fmt-header-only)
# Bytes of an SLCAN stream: the firmware's line decoder, and write-then-read of its frames.
fuzz_target(fuzz_slcan_decoder fuzz_slcan_decoder.cpp ${SLIMO_SOURCE_DIR}/firmware/protocol/slcan.cpp)
