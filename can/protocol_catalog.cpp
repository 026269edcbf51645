#include "can/protocol_catalog.hpp"

#include "can/embedded_definitions.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;

bool in(const fw::ProtocolDefinition& p, const fw::MessageDefinition& m) {
  for (std::uint8_t k = 0; k < p.message_count; ++k) {
    if (&p.messages[k] == &m) {
      return true;
    }
  }
  return false;
}

}  // namespace

const ProtocolSource& drive_protocol() {
  static const ProtocolSource p = read_protocol_text(kProtocolToml, "protocol.toml");
  return p;
}

const ProtocolSource& sil_bridge_protocol() {
  static const ProtocolSource p = read_protocol_text(kSilBridgeToml, "sil_bridge.toml");
  return p;
}

fw::FrameStatus decode_bus(const fw::CanFrame& f, std::uint8_t node_id, fw::DecodedFrame& out) {
  const fw::FrameStatus status = fw::decode(fw::kProtocol, f, node_id, out);
  return status == fw::FrameStatus::UnknownCommand
             ? fw::decode(fw::sil_bridge::kProtocol, f, node_id, out)
             : status;
}

const MessageSource& source_of(const fw::MessageDefinition& m) {
  const ProtocolSource& p = in(fw::kProtocol, m) ? drive_protocol() : sil_bridge_protocol();
  return *p.message(m.command);  // the tables are generated from these definitions (a test)
}

}  // namespace slimo::can
