# cmake -DPROTOCOL=protocol.toml -DSIL_BRIDGE=sil_bridge.toml -DOUT=header -P
# embed_definitions.cmake: the definitions' text as string constants, so that slimo's host
# tools (the DBC, names in messages, the replay's processor-timing signals) read the very
# definitions the firmware's tables were generated from, without the source tree.
set(text "// Generated at build time by can/embed_definitions.cmake: do not edit.\n#pragma once\n\n")
string(APPEND text "#include <string_view>\n\nnamespace slimo::can {\n\n")
foreach(constant_and_file "kProtocolToml;${PROTOCOL}" "kSilBridgeToml;${SIL_BRIDGE}")
  list(GET constant_and_file 0 constant)
  list(GET constant_and_file 1 file)
  file(READ ${file} toml)
  if(toml MATCHES "\\)slimo_toml\"")
    message(FATAL_ERROR "${file} holds the raw string's delimiter )slimo_toml\"")
  endif()
  string(APPEND text "inline constexpr std::string_view ${constant} = R\"slimo_toml(${toml})slimo_toml\";\n\n")
endforeach()
string(APPEND text "}  // namespace slimo::can\n")
file(WRITE ${OUT} "${text}")
