cmake_minimum_required(VERSION 3.25)
project(slimo VERSION 0.1.0 LANGUAGES CXX)

# slimo: hybrid sliding-mode position control (U. Benz, EPFL thesis 862, 1990).
# The host build is the default; the Cortex-M4F image uses toolchain/ (see README):
# `cmake --preset cortex-m4f` builds only the firmware and the board, hal/${SLIMO_BOARD}.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(CMAKE_CROSSCOMPILING)
  # A board is a folder under hal/ with its own CMakeLists.txt (hal/README.md).
  set(SLIMO_BOARD mps2_an386 CACHE STRING "The board of the cross build: a folder under hal/")
  file(GLOB board_lists RELATIVE ${PROJECT_SOURCE_DIR}/hal ${PROJECT_SOURCE_DIR}/hal/*/CMakeLists.txt)
  list(TRANSFORM board_lists REPLACE "/CMakeLists.txt$" "" OUTPUT_VARIABLE boards)
  if(NOT SLIMO_BOARD IN_LIST boards)
    list(JOIN boards ", " board_names)
    message(FATAL_ERROR "SLIMO_BOARD=${SLIMO_BOARD} is not a board: the boards are the folders "
                        "under hal/ with a CMakeLists.txt: ${board_names}")
  endif()
  add_subdirectory(firmware)
  add_subdirectory(hal/${SLIMO_BOARD})
  return()
endif()

option(SLIMO_BUILD_TESTS "Build the GoogleTest suite" ON)
# The host libraries are static and python/ links them into a shared module: position-
# independent code for all of them (after the cross build's return(): the image is not).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The `sanitize` preset: the whole host build (slimo itself, which the CLI tests run, and every
# test) under ASan and UBSan, any report fatal; and gcov line coverage for the firmware figure.
option(SLIMO_SANITIZE "Build the host code with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLIMO_COVERAGE "Instrument the host build for gcov line coverage" OFF)
# slimo with libstdc++ and libgcc linked in: a process then maps libc and libm only. Start-up
# is most of a short run's time, and on this machine most of start-up is page faults (about
# 20 us each), 40 % of them the dynamic loader's mapping and relocating of shared libraries.
# Off under the sanitizers, whose runtimes expect the shared C++ runtime.
if(SLIMO_SANITIZE)
  set(slimo_static_runtime_default OFF)
else()
  set(slimo_static_runtime_default ON)
endif()
option(SLIMO_STATIC_RUNTIME "Link the C++ runtime into slimo" ${slimo_static_runtime_default})
if(SLIMO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SLIMO_COVERAGE)
  # Absolute source paths in the notes files, so that gcovr finds every source however the
  # compiler was called (ccache's base directory makes the paths relative).
  add_compile_options(--coverage -fprofile-abs-path)
  add_link_options(--coverage)
endif()

# Warnings are errors for project code only (third-party headers are SYSTEM includes).
add_library(slimo_warnings INTERFACE)
target_compile_options(slimo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion -Werror)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# toml++ header-only: Debian ships it as a shared library besides the headers, which would
# pull libstdc++.so into slimo (see SLIMO_STATIC_RUNTIME in cli/CMakeLists.txt); fmt is used
# header-only for the same reason (fmt::fmt-header-only).
find_package(tomlplusplus REQUIRED)
get_target_property(slimo_toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_library(slimo_toml INTERFACE)
target_include_directories(slimo_toml SYSTEM INTERFACE ${slimo_toml_include})
target_compile_definitions(slimo_toml INTERFACE TOML_HEADER_ONLY=1)
find_package(msgpack REQUIRED CONFIG)  # the python-can udp_multicast wire format (libmsgpack-cxx-dev)

add_subdirectory(firmware)
add_subdirectory(plant_models)
add_subdirectory(io)
add_subdirectory(plot)
add_subdirectory(design)
add_subdirectory(parameters)
add_subdirectory(can)
add_subdirectory(sil)
add_subdirectory(identification)
add_subdirectory(campaign)
add_subdirectory(cli)
add_subdirectory(python)

if(SLIMO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
