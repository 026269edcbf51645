# CAN on the host: the buses behind one interface, SocketCAN management, the candump log,
# the firmware as a node, requests to a drive, replay and the protocol generator. It knows
# the protocol and the buses, not the simulator.
# The protocol generator: a definition read once, and the firmware tables, the DBC and the
# Markdown reference written from it (slimo-protocol-gen; `slimo can tables|dbc` use it too).
add_library(slimo_protocol_source STATIC
  protocol_source.cpp
  dbc_writer.cpp
  protocol_reference.cpp)
target_include_directories(slimo_protocol_source PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_protocol_source PUBLIC slimo_toml_reader PRIVATE fmt::fmt-header-only
                                            slimo_warnings)
add_executable(slimo-protocol-gen protocol_gen.cpp)
target_link_libraries(slimo-protocol-gen PRIVATE slimo_protocol_source slimo_io slimo_warnings)

# The definitions built into slimo, for the host tools' names and the DBC (protocol_catalog).
set(PROTOCOL_DIR ${PROJECT_SOURCE_DIR}/firmware/protocol)
set(EMBEDDED_DEFINITIONS ${PROJECT_BINARY_DIR}/generated/can/embedded_definitions.hpp)
add_custom_command(
  OUTPUT ${EMBEDDED_DEFINITIONS}
  COMMAND ${CMAKE_COMMAND} -DPROTOCOL=${PROTOCOL_DIR}/protocol.toml
          -DSIL_BRIDGE=${PROTOCOL_DIR}/sil_bridge.toml -DOUT=${EMBEDDED_DEFINITIONS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_definitions.cmake
  DEPENDS ${PROTOCOL_DIR}/protocol.toml ${PROTOCOL_DIR}/sil_bridge.toml
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_definitions.cmake
  COMMENT "Embedding the protocol definitions"
  VERBATIM)

add_library(slimo_can
  protocol_catalog.cpp
  ${EMBEDDED_DEFINITIONS}
  candump_log.cpp
  dbc_reader.cpp
  log_decoder.cpp
  drive_monitor.cpp
  can_bus.cpp
  controller_node.cpp
  drive_requests.cpp
  recording_bus.cpp
  replay.cpp
  bus_factory.cpp
  udp_bus.cpp
  socketcan_bus.cpp
  slcan_bus.cpp
  socketcan_netlink.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
target_include_directories(slimo_can PUBLIC ${PROJECT_SOURCE_DIR}
                                     PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(slimo_can PUBLIC slimo_firmware slimo_protocol_source nlohmann_json::nlohmann_json
                                PRIVATE slimo_toml_reader slimo_io fmt::fmt-header-only msgpackc-cxx
                                        PkgConfig::LIBSOCKETCAN slimo_warnings)
target_compile_definitions(slimo_can PRIVATE MSGPACK_NO_BOOST)

# Regenerates the committed protocol files from their definitions in one step: for each,
# the firmware tables, the DBC and the Markdown reference. A test fails when they are out of
# date.
add_custom_target(protocol
  COMMAND slimo-protocol-gen ${PROTOCOL_DIR}/protocol.toml ${PROTOCOL_DIR}/protocol_tables.hpp
          ${PROTOCOL_DIR}/slimo.dbc ${PROTOCOL_DIR}/protocol.md
  COMMAND slimo-protocol-gen ${PROTOCOL_DIR}/sil_bridge.toml
          ${PROTOCOL_DIR}/sil_bridge_tables.hpp ${PROTOCOL_DIR}/sil_bridge.dbc
          ${PROTOCOL_DIR}/sil_bridge.md
  COMMENT "Regenerating firmware/protocol/: tables, DBC and reference of each definition"
  VERBATIM)
