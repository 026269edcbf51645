#include "sil/pil/qemu_target.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sil/exec_program.hpp"

namespace slimo::pil {

namespace {

// A port the kernel says is free now (QEMU binds it a moment later).
int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(a);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length) != 0) {
    if (fd >= 0) {
      ::close(fd);
    }
    throw std::runtime_error("cannot find a free loopback port for QEMU's serial line");
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

// The lowest address an ARM ELF32 image loads to (its vector table), or none when the file is
// no such image (ELF header and program headers: the System V ABI, 32-bit little-endian).
std::optional<std::uint32_t> load_base(const std::filesystem::path& elf) {
  std::ifstream in(elf, std::ios::binary);
  std::array<unsigned char, 52> h{};
  if (!in.read(reinterpret_cast<char*>(h.data()), h.size()) || h[0] != 0x7F || h[1] != 'E' ||
      h[2] != 'L' || h[3] != 'F' || h[4] != 1 || h[5] != 1) {
    return std::nullopt;
  }
  const auto u16 = [](const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0] | p[1] << 8U);
  };
  const auto u32 = [&](const unsigned char* p) { return u16(p) | u16(p + 2) << 16U; };
  const std::uint32_t phoff = u32(&h[28]), phentsize = u16(&h[42]), phnum = u16(&h[44]);
  std::optional<std::uint32_t> base;
  for (std::uint32_t k = 0; k < phnum && phentsize >= 32; ++k) {
    std::array<unsigned char, 32> ph{};
    in.seekg(phoff + k * phentsize);
    if (!in.read(reinterpret_cast<char*>(ph.data()), ph.size())) {
      return std::nullopt;
    }
    const bool loads = u32(&ph[0]) == 1U && u32(&ph[16]) > 0U;  // PT_LOAD with file bytes
    if (loads && (!base || u32(&ph[12]) < *base)) {
      base = u32(&ph[12]);  // p_paddr: where the loader puts it
    }
  }
  return base;
}

}  // namespace

const TargetMachine& target_machine(std::string_view name) {
  for (const auto& m : kTargetMachines) {
    if (m.name == name) {
      return m;
    }
  }
  std::vector<std::string_view> names;
  for (const auto& m : kTargetMachines) {
    names.push_back(m.name);
  }
  throw std::runtime_error(
      fmt::format("--machine {}: no such target; use one of {}", name, fmt::join(names, ", ")));
}

QemuTarget::QemuTarget(const QemuSettings& settings) : settings_(settings) {
  if (!std::filesystem::is_regular_file(settings_.image)) {
    throw std::runtime_error(fmt::format(
        "{}: no firmware image (build it: cmake --preset {} && cmake --build --preset {})",
        settings_.image.string(), target_machine(settings_.machine).preset,
        target_machine(settings_.machine).preset));
  }
  const TargetMachine& machine = target_machine(settings_.machine);
  if (const auto base = load_base(settings_.image); base != machine.code_base) {
    throw std::runtime_error(fmt::format(
        "{}: {}, not an image for --machine {} (its code starts at 0x{:08X}); give that "
        "machine's image, or the machine this one is for",
        settings_.image.string(),
        base ? fmt::format("an image whose code starts at 0x{:08X}", *base)
             : std::string("not an ARM ELF32 image"),
        machine.name, machine.code_base));
  }
  port_ = free_loopback_port();
  log_ = ::memfd_create("slimo-qemu-log", MFD_CLOEXEC);  // dup2 makes QEMU's copies
  if (log_ < 0) {
    throw std::runtime_error("cannot make a memory file for QEMU's messages");
  }
  std::vector<std::string> args = {
      settings_.qemu,    "-machine",
      settings_.machine, "-nographic",
      "-monitor",        "none",
      "-icount",         fmt::format("shift={},align=off,sleep=off", settings_.icount_shift),
      "-serial",         fmt::format("tcp:127.0.0.1:{},server=on,wait=on,nodelay=on", port_),
      "-kernel",         settings_.image.string()};
  args.insert(args.end(), settings_.extra_args.begin(), settings_.extra_args.end());
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ == 0) {
    ::dup2(log_, STDOUT_FILENO);
    ::dup2(log_, STDERR_FILENO);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) {
      ::dup2(in, STDIN_FILENO);
    }
    sil::exec_program(args, parent);
  }
  if (pid_ < 0) {
    throw std::runtime_error("cannot start QEMU");
  }
  // A QEMU that is missing or refuses its arguments exits at once: report that, not a
  // connection timeout.
  for (int k = 0; k < 20; ++k) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error(fmt::format("{} did not start (exit {}): {}", settings_.qemu,
                                           WIFEXITED(status) ? WEXITSTATUS(status) : -1, log()));
    }
    if (log().find("waiting for connection") != std::string::npos) {
      return;
    }
    ::usleep(50'000);
  }
}

QemuTarget::~QemuTarget() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  ::close(log_);
}

std::string QemuTarget::bus() const {
  return fmt::format("slcan:tcp:127.0.0.1:{}", port_);
}

double QemuTarget::ns_per_instruction() const {
  return static_cast<double>(1U << static_cast<unsigned>(settings_.icount_shift));
}

std::string QemuTarget::log() const {
  std::string text;
  char chunk[4096];
  ssize_t n = 0;
  // pread: QEMU's writes move the shared offset, our reads must not.
  while ((n = ::pread(log_, chunk, sizeof(chunk), static_cast<off_t>(text.size()))) > 0) {
    text.append(chunk, static_cast<std::size_t>(n));
  }
  return text;
}

}  // namespace slimo::pil
