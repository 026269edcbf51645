# GoogleTest suite; tests/thesis is the reproduction suite (one test per figure or equation).
find_package(GTest REQUIRED)
include(GoogleTest)

function(slimo_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main slimo_cli slimo_warnings)
  target_compile_definitions(${name} PRIVATE
    SLIMO_BINARY="$<TARGET_FILE:slimo>"
    SLIMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SLIMO_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${SLIMO_TEST_PROPERTIES})
endfunction()

slimo_test(plant_models_test plant_models/plant_parameters_test.cpp plant_models/two_mass_plant_test.cpp
           plant_models/transition_cache_test.cpp)
slimo_test(design_test
  design/pole_placement_test.cpp
  design/zero_order_hold_test.cpp
  design/reference_gain_test.cpp
  design/default_poles_test.cpp
  design/sensitivity_sweep_test.cpp
  design/time_optimal_bound_test.cpp)
slimo_test(thesis_chapter5_test thesis/chapter5_design_test.cpp)
slimo_test(thesis_chapter6_test thesis/chapter6_design_test.cpp)
slimo_test(thesis_chapter6_sweep_test thesis/chapter6_sweep_test.cpp)
slimo_test(thesis_chapter5_sil_test thesis/chapter5_sil_test.cpp)
add_dependencies(thesis_chapter5_sil_test slimo)
slimo_test(thesis_chapter6_sil_test thesis/chapter6_sil_test.cpp)
add_dependencies(thesis_chapter6_sil_test slimo)
slimo_test(parameters_test parameters/parameter_file_test.cpp parameters/plant_file_test.cpp
           parameters/experiment_file_test.cpp)
slimo_test(cli_test cli/design_cli_test.cpp cli/sil_cli_test.cpp cli/sweep_cli_test.cpp
           cli/design_text_test.cpp cli/numbers_test.cpp cli/scenario_overlay_test.cpp
           cli/params_cli_test.cpp cli/verdict_cli_test.cpp cli/bounds_cli_test.cpp
           cli/version_cli_test.cpp cli/decode_cli_test.cpp cli/exit_status_cli_test.cpp
           cli/completion_cli_test.cpp cli/units_doc_test.cpp cli/si_limits_cli_test.cpp
           cli/si_units_cli_test.cpp cli/sil_plot_cli_test.cpp cli/monitor_terminal_test.cpp
           cli/identify_cli_test.cpp cli/identify_two_mass_cli_test.cpp
           cli/commission_cli_test.cpp cli/drive_session_test.cpp
           cli/digital_current_loop_cli_test.cpp)
target_compile_definitions(cli_test PRIVATE SLIMO_PROJECT_VERSION="${PROJECT_VERSION}"
                                            SLIMO_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
slimo_test(firmware_test
  firmware/limiter_test.cpp
  firmware/braking_curve_test.cpp
  firmware/control_law_test.cpp
  firmware/measurement_test.cpp
  firmware/closed_loop_test.cpp
  firmware/supervisor_test.cpp
  firmware/drive_controller_test.cpp
  firmware/parameter_validation_test.cpp
  firmware/speed_observer_test.cpp
  firmware/drive_can_node_test.cpp
  firmware/slcan_test.cpp
  firmware/structures_test.cpp
  firmware/identification_test.cpp)
slimo_test(campaign_test campaign/campaign_plan_test.cpp campaign/campaign_cli_test.cpp)
add_dependencies(campaign_test slimo)
# The board drivers that QEMU cannot run, against register-level models (issue 18).
slimo_test(hal_test hal/bxcan_test.cpp hal/quadrature_encoder_test.cpp
           hal/fast_current_loop_test.cpp hal/independent_watchdog_test.cpp
           hal/flash_storage_test.cpp hal/drv8301_test.cpp hal/bridge_pwm_test.cpp
           hal/injected_adc_test.cpp hal/clock_tree_test.cpp
           hal/gpio_test.cpp hal/can_link_test.cpp hal/axis_bring_up_test.cpp
           hal/external_loop_test.cpp hal/fault_interrupt_test.cpp)
slimo_test(sil_test sil/exact_propagation_test.cpp sil/verdict_test.cpp sil/trace_rate_test.cpp
           sil/floor_exact_test.cpp sil/digital_current_loop_test.cpp)
slimo_test(identification_test identification/rigid_identification_test.cpp
           identification/two_mass_identification_test.cpp identification/current_model_test.cpp
           identification/experiment_replicas_test.cpp)
target_link_libraries(identification_test PRIVATE slimo_identification)
slimo_test(io_test io/output_file_test.cpp io/output_paths_test.cpp)
target_link_libraries(io_test PRIVATE slimo_io)
slimo_test(can_test can/protocol_test.cpp can/candump_log_test.cpp can/candump_tools_test.cpp
  can/can_sil_test.cpp can/replay_test.cpp can/udp_bus_test.cpp
  can/two_process_test.cpp can/socketcan_test.cpp can/slcan_bus_test.cpp can/dbc_reader_test.cpp
  can/log_decoder_test.cpp can/drive_monitor_test.cpp)
add_dependencies(can_test slimo slimo-protocol-gen)
target_link_libraries(can_test PRIVATE slimo_can msgpackc-cxx)  # udp_bus_test packs junk
target_compile_definitions(can_test PRIVATE SLIMO_PROTOCOL_GEN="$<TARGET_FILE:slimo-protocol-gen>")
# The SocketCAN VM runs a static check program and slimo in a busybox initramfs: no sanitizer
# runtime there (and -static excludes ASan), so the sanitize build leaves it to the host build.
if(NOT SLIMO_SANITIZE)
  include(can/socketcan_vm.cmake)
endif()
slimo_test(firmware_no_heap_test firmware/no_heap_test.cpp)
target_compile_options(firmware_no_heap_test PRIVATE -fno-builtin)  # malloc stays a call
target_link_options(firmware_no_heap_test PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)

# The sanitize build's objects call the sanitizer runtime: the symbol check is the plain build's.
if(NOT SLIMO_SANITIZE)
  # Link check: the firmware library and the control step instantiated with the firmware's
  # flags reference no heap, exception, RTTI or stdio symbol.
  add_library(firmware_step_instance OBJECT firmware/instantiate_drive_controller.cpp)
  target_link_libraries(firmware_step_instance PRIVATE slimo_firmware)
  target_compile_options(firmware_step_instance PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra
                                                        -Wconversion -Wshadow
                                                        -Wdouble-promotion -Werror)
  add_test(NAME firmware_link_check_no_heap
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                   "-DOBJECTS=$<TARGET_FILE:slimo_firmware>;$<TARGET_OBJECTS:firmware_step_instance>"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/check_no_heap_symbols.cmake)
endif()
add_dependencies(cli_test slimo)

# Independent peer: scipy (Debian's python3-scipy) computes pole placements and ZOH
# discretizations of random systems; the C++ test compares. Not optional: a missing scipy
# fails the setup test and with it the comparison.
set(PEER_JSON ${CMAKE_CURRENT_BINARY_DIR}/scipy_peer.json)
add_test(NAME peer_reference_scipy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/peer/scipy_peer.py ${PEER_JSON})
set_tests_properties(peer_reference_scipy PROPERTIES FIXTURES_SETUP scipy_peer)
set(SLIMO_TEST_PROPERTIES FIXTURES_REQUIRED scipy_peer ENVIRONMENT SLIMO_PEER_JSON=${PEER_JSON})
slimo_test(peer_test peer/peer_test.cpp)
unset(SLIMO_TEST_PROPERTIES)

# Independent peer of the SIL: SUNDIALS CVODE (Debian's libsundials-dev) integrates the bench
# and the two-mass axis with a plant, current loop and friction of its own (tests/peer/);
# the controller is the real firmware. The test compares; the benchmarks set the speeds side
# by side.
find_package(SUNDIALS REQUIRED COMPONENTS cvode)
add_library(slimo_cvode_peer STATIC peer/cvode_peer.cpp)
target_include_directories(slimo_cvode_peer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_cvode_peer PUBLIC slimo_cli PRIVATE SUNDIALS::cvode slimo_warnings)
slimo_test(cvode_peer_test peer/cvode_peer_test.cpp)
target_link_libraries(cvode_peer_test PRIVATE slimo_cvode_peer)

# Under the sanitizers (the `sanitize` preset) the suite is the host code's: the benchmarks
# (timings, not checks), the clang libFuzzer targets (their own ASan build) and the cross-built
# images with their QEMU runs (no host code instrumented that the host build does not run) are
# the plain build's.
if(NOT SLIMO_SANITIZE)
  # Benchmarks (Google Benchmark): build/bin/slimo_benchmarks; the figures are in the README.
  # ctest runs them briefly so that they keep working.
  find_package(benchmark REQUIRED)
  add_executable(slimo_benchmarks benchmarks/control_step_benchmark.cpp benchmarks/sil_benchmark.cpp
                                  benchmarks/sweep_benchmark.cpp benchmarks/cvode_peer_benchmark.cpp
                                  benchmarks/command_benchmark.cpp)
  target_include_directories(slimo_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(slimo_benchmarks PRIVATE SLIMO_BINARY="$<TARGET_FILE:slimo>")
  add_dependencies(slimo_benchmarks slimo)
  target_link_libraries(slimo_benchmarks PRIVATE benchmark::benchmark slimo_cli slimo_cvode_peer
                                                 slimo_warnings)
  add_test(NAME benchmarks_run COMMAND slimo_benchmarks --benchmark_min_time=0.01)

  # libFuzzer targets (clang) for the drive's frame handling, the candump parser and the SLCAN
  # decoder, run for a bounded time (tests/fuzz/).
  add_test(NAME fuzz_frames_and_candump_lines
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DBUILD=${CMAKE_BINARY_DIR}/fuzz -DSECONDS=20 -DSLIMO=$<TARGET_FILE:slimo>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzers.cmake)
  set_tests_properties(fuzz_frames_and_candump_lines PROPERTIES TIMEOUT 600)

  # The Cortex-M4F images (issue 7): built with the cross toolchain into build/cortex-m4f (the
  # `cortex-m4f` preset's directory), their image checks proven to refuse the heap and printf,
  # and the processor-in-the-loop runs in QEMU compared with the host SIL.
  set(TARGET_BUILD ${CMAKE_BINARY_DIR}/cortex-m4f)
  add_test(NAME target_image_build
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${TARGET_BUILD}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/target/build_image.cmake)
  set_tests_properties(target_image_build PROPERTIES FIXTURES_SETUP target_image TIMEOUT 600)
  # The ODrive v3 port's images (issue 18), its netduinoplus2 variant for the PIL runs.
  set(ODRIVE_BUILD ${CMAKE_BINARY_DIR}/odrive-v3)
  add_test(NAME target_image_build_odrive_v3
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${ODRIVE_BUILD}
                   -DBOARD=odrive_v3 -P ${CMAKE_CURRENT_SOURCE_DIR}/target/build_image.cmake)
  set_tests_properties(target_image_build_odrive_v3 PROPERTIES FIXTURES_SETUP target_image
                                                               TIMEOUT 600)
  # The drive image to flash: its vectors, its board settings' refusals, and its two flashing
  # targets, which on this machine (no probe, no board) must fail saying so.
  add_test(NAME odrive_drive_image_vectors_and_settings
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${ODRIVE_BUILD}
                   -DNM=arm-none-eabi-nm -DOBJCOPY=arm-none-eabi-objcopy -DCXX=${CMAKE_CXX_COMPILER}
                   -DARM_CXX=arm-none-eabi-g++
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/target/check_odrive_image.cmake)
  add_test(NAME odrive_flash_through_openocd_without_a_probe_says_so
           COMMAND ${CMAKE_COMMAND} --build ${ODRIVE_BUILD} --target flash)
  set_tests_properties(odrive_flash_through_openocd_without_a_probe_says_so PROPERTIES
                       PASS_REGULAR_EXPRESSION "Error: open failed")
  add_test(NAME odrive_flash_through_dfu_without_a_board_says_so
           COMMAND ${CMAKE_COMMAND} --build ${ODRIVE_BUILD} --target flash-dfu)
  set_tests_properties(odrive_flash_through_dfu_without_a_board_says_so PROPERTIES
                       PASS_REGULAR_EXPRESSION "No DFU capable USB device available")
  set_tests_properties(odrive_drive_image_vectors_and_settings
                       odrive_flash_through_openocd_without_a_probe_says_so
                       odrive_flash_through_dfu_without_a_board_says_so
                       PROPERTIES FIXTURES_REQUIRED target_image TIMEOUT 300 RUN_SERIAL TRUE)
  add_test(NAME target_image_check_refuses_heap_and_printf
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DBUILD=${CMAKE_CURRENT_BINARY_DIR}/target_probe -DCXX=arm-none-eabi-g++
                   -DNM=arm-none-eabi-nm -DSIZE=arm-none-eabi-size
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/target/check_rejects_forbidden.cmake)
  # SLIMO_BOARD chooses the board of the cross build: one without a folder under hal/ is refused.
  add_test(NAME target_unknown_board_is_refused
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DBUILD=${CMAKE_CURRENT_BINARY_DIR}/target_unknown_board
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/target/check_unknown_board.cmake)
  # The images of the mps2-an386 boot in QEMU: the SIL-bridge image in the PIL runs
  # (pil_test.cpp), the plain drive image on its own tick (drive_image_test.cpp), it and the
  # emulated-axis image as a drive on its own axis (own_axis_test.cpp).
  set(SLIMO_TEST_PROPERTIES FIXTURES_REQUIRED target_image TIMEOUT 300 RUN_SERIAL TRUE)
  slimo_test(target_test target/pil_test.cpp target/drive_image_test.cpp target/own_axis_test.cpp)
  target_compile_definitions(target_test PRIVATE SLIMO_TARGET_IMAGE_DIR="${TARGET_BUILD}/bin"
                                                 SLIMO_ODRIVE_IMAGE_DIR="${ODRIVE_BUILD}/bin")
  add_dependencies(target_test slimo)
  unset(SLIMO_TEST_PROPERTIES)
endif()

# docs/architecture.md against the code: every part a folder, every arrow an include, no
# include across parts along an arrow it does not draw (tests/architecture/); and the
# check's own refusals on small trees.
add_test(NAME architecture_matches_docs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_architecture.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME architecture_check_refuses_drift
         COMMAND /usr/bin/python3
                 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_architecture_test.py)

# The Python package (python/, docs/python.md): pytest on the module in the build tree, each
# answer compared with the slimo executable's; and the example of docs/python.md run as written.
if(TARGET _slimo)
  foreach(part design sil parameters candump identify doc_example)
    add_test(NAME python_${part}
             COMMAND ${SLIMO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${part}.py)
    set_tests_properties(python_${part} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${SLIMO_PYTHON_DIR};SLIMO_BINARY=$<TARGET_FILE:slimo>;SLIMO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

# Issue 20's targets (in position within 1.10 times the time-optimal bound, at most one count
# past the set point, at most one current-limit reversal) over docs/positioning/grid.py's cases:
# the README table's count-boundary set points, and each case with its set point at 20 places
# inside a count. The shares required are a floor under what the README states, not the
# issue's whole goal.
# A campaign as a job array on a real single-node Slurm started by the test (issue 19).
add_test(NAME slurm_campaign_job_array_equals_one_process
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign/slurm_campaign_test.sh $<TARGET_FILE:slimo>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm-state)
set_tests_properties(slurm_campaign_job_array_equals_one_process PROPERTIES TIMEOUT 300)
# Issue 18's lowest sampling rate of the digital current loop for the bench of fig. 5.34
# (docs/digital_current_loop/lowest_rate.py): the README states it.
add_test(NAME digital_current_loop_lowest_rate_for_the_bench
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/docs/digital_current_loop/lowest_rate.py
                 ${CMAKE_BINARY_DIR} --expect 18000)
add_test(NAME positioning_braking_curve_on_count_boundaries
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/docs/positioning/grid.py
                 ${CMAKE_BINARY_DIR} braking-curve --require 0.85)
add_test(NAME positioning_braking_curve_inside_counts
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/docs/positioning/grid.py
                 ${CMAKE_BINARY_DIR} braking-curve 20 --require 0.72)
