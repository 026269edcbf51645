// The firmware image running in QEMU (mps2-an386 or netduinoplus2), its UART a TCP server on
// the loopback that the host's SLCAN transport connects to (`--bus slcan:tcp:127.0.0.1:PORT`). QEMU
// runs with -icount, so that the guest's timer counts executed instructions (2^shift ns each) and
// the step timing it reports is an instruction count, not the host's speed.
#pragma once

#include <sys/types.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace slimo::pil {

// The QEMU machines a PIL run boots, each with the SIL-bridge image built for it, the CMake
// preset that builds it (into build/<preset>), and where its code memory starts (an image
// linked for another machine is refused, not booted into silence).
struct TargetMachine {
  std::string_view name;    // QEMU's -machine
  std::string_view preset;  // the cross build's preset and build/ folder
  std::string_view image;   // in build/<preset>/bin
  std::uint32_t code_base;  // the vector table's address: the image's first segment
};
inline constexpr std::array kTargetMachines{
    TargetMachine{"mps2-an386", "cortex-m4f", "slimo-mps2-an386.elf", 0x00000000U},
    TargetMachine{"netduinoplus2", "odrive-v3", "slimo-odrive-v3-netduinoplus2.elf", 0x08000000U},
};
// The machine named `name`; throws listing them when there is none.
[[nodiscard]] const TargetMachine& target_machine(std::string_view name);

struct QemuSettings {
  std::filesystem::path image;           // the .elf
  std::string qemu = "qemu-system-arm";  // found on PATH
  std::string machine = "mps2-an386";
  int icount_shift = 6;  // each guest instruction advances time 2^shift ns (see README)
  std::vector<std::string> extra_args;  // more QEMU options (a test's -device loader)
};

class QemuTarget {
 public:
  // Starts QEMU on a free loopback port; throws when the image or QEMU cannot be found.
  explicit QemuTarget(const QemuSettings& settings);
  QemuTarget(const QemuTarget&) = delete;
  QemuTarget& operator=(const QemuTarget&) = delete;
  ~QemuTarget();  // stops QEMU

  // The --bus spec that reaches the firmware's UART.
  [[nodiscard]] std::string bus() const;
  // Virtual nanoseconds per guest instruction.
  [[nodiscard]] double ns_per_instruction() const;
  // QEMU's own messages so far (for an error report).
  [[nodiscard]] std::string log() const;

 private:
  QemuSettings settings_;
  int port_ = 0;
  pid_t pid_ = -1;
  int log_ = -1;  // QEMU's stdout and stderr: an anonymous memory file, nothing left on disk
};

}  // namespace slimo::pil
