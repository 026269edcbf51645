// libFuzzer: arbitrary frames reach the drive's CAN node, one control step after each. Every
// frame is decoded and handled or refused; the drive must never crash, never apply an invalid
// parameter set, and never lose count of a refusal. The input is a sequence of 13-byte
// records: the id (4 bytes), flags (extended, remote, error; the length in the high nibble)
// and 8 data bytes. The drive starts from the valid set in $SLIMO_FUZZ_PARAMS (binary) so
// that enable, set points, telemetry and parameter transfers are all reachable.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/drive_can_node.hpp"
#include "firmware/drive_controller.hpp"
#include "firmware/parameter_validation.hpp"
#include "hal/host/host_hal.hpp"

namespace {

using slimo::firmware::DriveCanNode;
using slimo::firmware::DriveController;
using slimo::hal::host::HostHal;

constexpr std::size_t kRecord = 4 + 1 + 8;
slimo::firmware::ParameterSet start_set{};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  if (const char* path = std::getenv("SLIMO_FUZZ_PARAMS")) {
    if (std::FILE* f = std::fopen(path, "rb")) {
      if (std::fread(&start_set, sizeof(start_set), 1, f) != 1) {
        std::abort();
      }
      std::fclose(f);
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  HostHal hal;
  DriveController<HostHal> drive(hal);
  DriveCanNode<DriveController<HostHal>> node(drive, 1);
  (void)drive.load_parameters(start_set);
  std::uint64_t refused_before = 0;
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    slimo::firmware::protocol::CanFrame f;
    std::memcpy(&f.id, bytes + at, 4);
    const std::uint8_t flags = bytes[at + 4];
    f.id &= (flags & 1U) != 0 ? 0x1FFFFFFFU : 0x7FFU;
    f.extended = (flags & 1U) != 0;
    f.remote = (flags & 2U) != 0;
    f.error = (flags & 4U) != 0;
    f.length = static_cast<std::uint8_t>((flags >> 4U) % 9U);
    std::memcpy(f.data.data(), bytes + at + 5, 8);
    (void)node.receive(f);
    drive.step();
    node.after_step(drive.telemetry().step);
    slimo::firmware::protocol::CanFrame out;
    while (node.pop(out)) {
    }
    if (drive.parameters_valid() && !slimo::firmware::validate(drive.parameters()).ok()) {
      std::abort();  // an invalid set was applied
    }
    const std::uint64_t refused = node.rejected().total();
    if (refused < refused_before) {
      std::abort();  // a counter went back
    }
    refused_before = refused;
  }
  return 0;
}
