#include "sil/pil/qemu_target.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <vector>

#include <fmt/format.h>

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

}  // namespace

QemuTarget::QemuTarget(const QemuSettings& settings) : settings_(settings) {
  if (!std::filesystem::is_regular_file(settings_.image)) {
    throw std::runtime_error(fmt::format(
        "{}: no firmware image (build it: cmake --preset cortex-m4f && cmake --build --preset "
        "cortex-m4f)",
        settings_.image.string()));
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
