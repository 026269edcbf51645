# The SocketCAN backend against a real kernel. This machine's kernel may lack AF_CAN, so
# socketcan_vm.sh boots Debian's own kernel (linux-image-amd64: can, can-raw, can-dev, vcan
# modules) under qemu with an initramfs of busybox-static, the modules, the check program and
# slimo (socketcan_vm_slimo.sh), or runs them natively where the host has AF_CAN and vcan. Not optional: a kernel that
# cannot be fetched or a VM that does not boot fails the test with the reason.

# The VM has no shared libraries: the check is linked statically. Debian ships no static
# libfmt, so fmt is used header-only; libsocketcan.a comes with libsocketcan-dev.
add_executable(socketcan_vm_check
  can/socketcan_vm_check.cpp
  ${PROJECT_SOURCE_DIR}/can/socketcan_bus.cpp
  ${PROJECT_SOURCE_DIR}/can/socketcan_netlink.cpp
  ${PROJECT_SOURCE_DIR}/can/bus_factory.cpp
  ${PROJECT_SOURCE_DIR}/can/udp_bus.cpp
  ${PROJECT_SOURCE_DIR}/can/slcan_bus.cpp
  ${PROJECT_SOURCE_DIR}/firmware/protocol/slcan.cpp)
target_include_directories(socketcan_vm_check PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(socketcan_vm_check PRIVATE fmt::fmt-header-only nlohmann_json::nlohmann_json
                                                 msgpackc-cxx socketcan slimo_warnings)
target_compile_definitions(socketcan_vm_check PRIVATE MSGPACK_NO_BOOST)
target_link_options(socketcan_vm_check PRIVATE -static)

# The kernel package is downloaded once into build/vm-cache (~70 MB), as a fixture.
set(SOCKETCAN_VM ${CMAKE_CURRENT_SOURCE_DIR}/can/socketcan_vm.sh)
set(SOCKETCAN_VM_CACHE ${CMAKE_BINARY_DIR}/vm-cache)
add_test(NAME socketcan_vm_kernel COMMAND bash ${SOCKETCAN_VM} fetch ${SOCKETCAN_VM_CACHE})
set_tests_properties(socketcan_vm_kernel PROPERTIES FIXTURES_SETUP socketcan_kernel TIMEOUT 1200)
add_test(NAME socketcan_vm COMMAND bash ${SOCKETCAN_VM} run ${SOCKETCAN_VM_CACHE}
                                   $<TARGET_FILE:socketcan_vm_check> $<TARGET_FILE:slimo>)
set_tests_properties(socketcan_vm PROPERTIES FIXTURES_REQUIRED socketcan_kernel TIMEOUT 300)
