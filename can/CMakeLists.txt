# CAN on the host: the buses behind one interface, SocketCAN management, the candump log,
# the firmware as a node, requests to a drive, replay and the protocol generator. It knows
# the protocol and the buses, not the simulator.
add_library(slimo_can
  protocol_source.cpp
  dbc_writer.cpp
  candump_log.cpp
  can_bus.cpp
  controller_node.cpp
  drive_requests.cpp
  replay.cpp
  bus_factory.cpp
  udp_bus.cpp
  socketcan_bus.cpp
  slcan_bus.cpp
  socketcan_netlink.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
target_include_directories(slimo_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_can PUBLIC slimo_firmware nlohmann_json::nlohmann_json
                                PRIVATE slimo_toml_reader fmt::fmt msgpackc-cxx
                                        PkgConfig::LIBSOCKETCAN slimo_warnings)
target_compile_definitions(slimo_can PRIVATE MSGPACK_NO_BOOST)

# Regenerates the committed protocol files from firmware/protocol/protocol.toml: the tables,
# then (after a rebuild with them) the DBC. A test fails when they are out of date.
set(PROTOCOL_DIR ${PROJECT_SOURCE_DIR}/firmware/protocol)
add_custom_target(protocol
  COMMAND ${CMAKE_COMMAND} -DSLIMO=$<TARGET_FILE:slimo> -DARGS=can|tables|${PROTOCOL_DIR}/protocol.toml
          -DOUT=${PROTOCOL_DIR}/protocol_tables.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/write_output.cmake
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target slimo
  COMMAND ${CMAKE_COMMAND} -DSLIMO=$<TARGET_FILE:slimo> -DARGS=can|dbc
          -DOUT=${PROTOCOL_DIR}/slimo.dbc -P ${CMAKE_CURRENT_SOURCE_DIR}/write_output.cmake
  DEPENDS slimo
  COMMENT "Regenerating firmware/protocol/protocol_tables.hpp and slimo.dbc"
  VERBATIM)
