#include "can/slcan_bus.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>

#include <fmt/format.h>

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;
using Clock = std::chrono::steady_clock;
// A stream that stays full this long has no reader: an error rather than a hang.
constexpr std::chrono::milliseconds kSendTimeout{1000};
constexpr std::chrono::milliseconds kConnectRetry{50};

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw std::system_error(errno, std::generic_category(), fmt::format("{}: {}", name, what));
}

std::chrono::milliseconds left_until(Clock::time_point deadline) {
  return std::max(std::chrono::milliseconds(0),
                  std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
}

std::uint16_t port_of(const std::string& text, const std::string& whole) {
  if (!text.empty() && text.size() <= 5 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const unsigned long p = std::stoul(text);
    if (p > 0 && p <= 65535) {
      return static_cast<std::uint16_t>(p);
    }
  }
  throw std::invalid_argument(fmt::format("slcan:{}: '{}' is not a port (1..65535)", whole, text));
}

std::optional<speed_t> speed_of(std::uint32_t baud) {
  static constexpr std::pair<std::uint32_t, speed_t> kSpeeds[] = {
      {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
      {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
      {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1500000, B1500000},
      {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000}};
  for (const auto& [rate, speed] : kSpeeds) {
    if (rate == baud) {
      return speed;
    }
  }
  return std::nullopt;
}

// A pseudo-terminal (Unix98 master or slave): its speed means nothing and may be refused.
bool is_pty(int fd) {
  struct stat s {};
  if (::fstat(fd, &s) != 0 || !S_ISCHR(s.st_mode)) {
    return false;
  }
  const unsigned m = major(s.st_rdev);
  return (m >= 128 && m <= 143) || (m == 5 && minor(s.st_rdev) == 2);
}

// Raw mode (no echo, no line editing, no CR/LF translation) and, if given, the speed; nothing
// for a descriptor that is not a tty (a socket, a FIFO).
void make_raw(int fd, std::optional<speed_t> speed, const std::string& name) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    return;
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const termios raw = t;
  if (speed) {
    ::cfsetispeed(&t, *speed);
    ::cfsetospeed(&t, *speed);
  }
  if (::tcsetattr(fd, TCSANOW, &t) == 0) {
    return;
  }
  if (speed && is_pty(fd) && ::tcsetattr(fd, TCSANOW, &raw) == 0) {
    return;  // a pty that refuses the speed: it has none
  }
  fail(name, speed ? "cannot set raw mode and the baud rate (tcsetattr)"
                   : "cannot set raw mode (tcsetattr)");
}

int open_device(const SlcanEndpoint& e, const std::string& name) {
  const std::optional<speed_t> speed = speed_of(e.baud);
  if (!speed) {
    throw std::invalid_argument(fmt::format("{}: unsupported baud rate {}", name, e.baud));
  }
  const int fd = ::open(e.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    fail(name, "open");
  }
  try {
    make_raw(fd, speed, name);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return fd;
}

// One attempt on one address: the connected socket, or -1 with the reason in `error`.
int try_connect(const addrinfo& a, std::chrono::milliseconds timeout, std::string& error) {
  const int fd = ::socket(a.ai_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::strerror(errno);
    return -1;
  }
  int status = ::connect(fd, a.ai_addr, a.ai_addrlen) == 0 ? 0 : errno;
  if (status == EINPROGRESS) {  // a remote host: wait for the handshake, not longer than allowed
    pollfd p{fd, POLLOUT, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    socklen_t size = sizeof(status);
    status = ready > 0 && ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &status, &size) == 0 ? status
             : ready == 0                                                             ? ETIMEDOUT
                                                                                      : errno;
  }
  if (status != 0) {
    error = std::strerror(status);
    ::close(fd);
    return -1;
  }
  return fd;
}

// The serial port's server may still be starting (QEMU with -serial tcp:..,server=on): retry
// every 50 ms until the timeout, then fail with the last reason.
int connect_tcp(const SlcanEndpoint& e, std::chrono::milliseconds timeout,
                const std::string& name) {
  const auto deadline = Clock::now() + timeout;
  const std::string port = std::to_string(e.port);
  std::string error = "no address";
  for (;;) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* found = nullptr;
    const int resolved = ::getaddrinfo(e.host.c_str(), port.c_str(), &hints, &found);
    if (resolved != 0 && resolved != EAI_AGAIN) {
      throw std::runtime_error(
          fmt::format("{}: cannot resolve '{}': {}", name, e.host, ::gai_strerror(resolved)));
    }
    int fd = -1;
    for (const addrinfo* a = found; a != nullptr && fd < 0; a = a->ai_next) {
      fd = try_connect(*a, std::max(left_until(deadline), std::chrono::milliseconds(1)), error);
    }
    if (found != nullptr) {
      ::freeaddrinfo(found);
    }
    if (resolved == EAI_AGAIN) {
      error = ::gai_strerror(resolved);
    }
    if (fd >= 0) {
      const int on = 1;
      if (::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof(on)) != 0) {
        ::close(fd);
        fail(name, "TCP_NODELAY");
      }
      return fd;
    }
    if (Clock::now() >= deadline) {
      throw std::runtime_error(fmt::format(
          "{}: cannot connect to {}:{} within {} ms ({}); is the serial port's server (QEMU's "
          "-serial tcp:HOST:PORT,server=on) running?",
          name, e.host, e.port, timeout.count(), error));
    }
    std::this_thread::sleep_for(std::min(kConnectRetry, left_until(deadline)));
  }
}

std::string name_of(const SlcanEndpoint& e) {
  if (!e.tcp) {
    return "slcan:" + e.path;
  }
  return e.host.find(':') != std::string::npos ? fmt::format("slcan:tcp:[{}]:{}", e.host, e.port)
                                               : fmt::format("slcan:tcp:{}:{}", e.host, e.port);
}

std::int64_t realtime_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

SlcanEndpoint parse_slcan_endpoint(const std::string& text) {
  SlcanEndpoint e;
  if (text.rfind("tcp:", 0) == 0) {
    e.tcp = true;
    const std::string rest = text.substr(4);
    std::size_t colon = std::string::npos;
    if (!rest.empty() && rest.front() == '[') {  // [v6]:port
      const auto close = rest.find(']');
      if (close == std::string::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
        throw std::invalid_argument(fmt::format("slcan:{}: write tcp:[ADDRESS]:PORT", text));
      }
      e.host = rest.substr(1, close - 1);
      colon = close + 1;
    } else {
      colon = rest.rfind(':');
      if (colon == std::string::npos) {
        throw std::invalid_argument(fmt::format("slcan:{}: write tcp:HOST:PORT", text));
      }
      e.host = rest.substr(0, colon);
      if (e.host.find(':') != std::string::npos) {
        throw std::invalid_argument(
            fmt::format("slcan:{}: an IPv6 address goes in brackets: tcp:[ADDRESS]:PORT", text));
      }
    }
    if (e.host.empty()) {
      throw std::invalid_argument(fmt::format("slcan:{}: no host", text));
    }
    e.port = port_of(rest.substr(colon + 1), text);
    return e;
  }
  e.path = text;
  const auto at = text.rfind('@');
  if (at != std::string::npos && at + 1 < text.size() &&
      std::all_of(text.begin() + static_cast<std::ptrdiff_t>(at) + 1, text.end(),
                  [](char c) { return c >= '0' && c <= '9'; })) {
    e.path = text.substr(0, at);
    const std::string digits = text.substr(at + 1);
    if (digits.size() > 7 || !speed_of(static_cast<std::uint32_t>(std::stoul(digits)))) {
      throw std::invalid_argument(fmt::format("slcan:{}: unsupported baud rate {}", text, digits));
    }
    e.baud = static_cast<std::uint32_t>(std::stoul(digits));
  }
  if (e.path.empty()) {
    throw std::invalid_argument("slcan: no device path (slcan:PATH or slcan:tcp:HOST:PORT)");
  }
  return e;
}

SlcanBus::SlcanBus(const SlcanEndpoint& endpoint, const SlcanOptions& options)
    : name_(name_of(endpoint)), options_(options) {
  fd_ = endpoint.tcp ? connect_tcp(endpoint, options.connect_timeout, name_)
                     : open_device(endpoint, name_);
  start();
}

SlcanBus::SlcanBus(int fd, std::string name, const SlcanOptions& options)
    : fd_(fd), name_(std::move(name)), options_(options) {
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags < 0 || ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK) != 0) {
    const int error = errno;
    ::close(fd_);
    errno = error;
    fail(name_, "fcntl(O_NONBLOCK)");
  }
  try {
    make_raw(fd_, std::nullopt, name_);
  } catch (...) {
    ::close(fd_);
    throw;
  }
  start();
}

void SlcanBus::start() {
  struct stat s {};
  socket_ = ::fstat(fd_, &s) == 0 && S_ISSOCK(s.st_mode);
  if (!options_.open_channel) {
    return;
  }
  if (options_.bitrate_code > 8) {
    ::close(fd_);
    throw std::invalid_argument(fmt::format("{}: bit rate code S{} (0..8)", name_,
                                            static_cast<unsigned>(options_.bitrate_code)));
  }
  const std::string open = fmt::format("C\rS{}\rO\r", static_cast<unsigned>(options_.bitrate_code));
  try {
    write_all(open);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

SlcanBus::~SlcanBus() {
  if (options_.open_channel) {  // best effort, never blocks: the peer may be gone
    const char close[] = {'C', '\r'};
    if (socket_) {
      (void)::send(fd_, close, sizeof(close), MSG_NOSIGNAL | MSG_DONTWAIT);
    } else {
      (void)::write(fd_, close, sizeof(close));
    }
  }
  ::close(fd_);
}

std::uint64_t SlcanBus::malformed() const {
  const fw::SlcanCounters& c = decoder_.counters();
  return c.rejected_total() - c.rejected_count(fw::SlcanReject::EmptyLine);
}

std::uint64_t SlcanBus::skipped() const {
  const fw::SlcanCounters& c = decoder_.counters();
  return std::uint64_t{c.commands} + c.replies + c.bells +
         c.rejected_count(fw::SlcanReject::EmptyLine);
}

bool SlcanBus::wait(short events, std::chrono::milliseconds timeout) const {
  pollfd p{fd_, events, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready < 0) {
    if (errno == EINTR) {
      return false;
    }
    fail(name_, "poll");
  }
  if (ready > 0 && (p.revents & events) == 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
    throw std::runtime_error(fmt::format("{}: the peer has gone (the stream hung up)", name_));
  }
  return ready > 0;
}

void SlcanBus::write_all(std::span<const char> bytes) {
  const auto deadline = Clock::now() + kSendTimeout;
  while (!bytes.empty()) {
    const ssize_t n = socket_ ? ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL)
                              : ::write(fd_, bytes.data(), bytes.size());
    if (n > 0) {
      bytes = bytes.subspan(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      fail(name_, "write");
    }
    if (Clock::now() >= deadline) {
      errno = ETIMEDOUT;
      fail(name_, fmt::format("write: nobody has read for {} ms", kSendTimeout.count()));
    }
    (void)wait(POLLOUT, std::min(left_until(deadline), std::chrono::milliseconds(10)));
  }
}

void SlcanBus::send(const BusFrame& f) {
  std::array<char, fw::kSlcanMaxFrameLine> line{};
  const std::size_t n = f.frame.error ? 0 : fw::encode_slcan(f.frame, line);
  if (n == 0) {
    throw std::invalid_argument(
        fmt::format("{}: only well-formed data and remote frames can be sent", name_));
  }
  write_all(std::span<const char>(line.data(), n));
}

bool SlcanBus::receive(BusFrame& out, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    while (begin_ < end_) {
      std::optional<fw::SlcanLine> line;
      begin_ += decoder_.feed(std::span<const char>(input_.data() + begin_, end_ - begin_), line);
      if (line && line->kind == fw::SlcanKind::Frame) {
        out = {read_time_us_, line->frame};
        return true;
      }
    }
    if (!wait(POLLIN, left_until(deadline))) {
      if (Clock::now() >= deadline) {
        return false;
      }
      continue;  // EINTR
    }
    const ssize_t n = ::read(fd_, input_.data(), input_.size());
    if (n > 0) {
      begin_ = 0;
      end_ = static_cast<std::size_t>(n);
      read_time_us_ = realtime_us();
      continue;
    }
    if (n == 0) {
      throw std::runtime_error(fmt::format("{}: the peer closed the connection", name_));
    }
    if (errno == EIO) {
      throw std::runtime_error(fmt::format("{}: the peer has gone (EIO)", name_));
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      fail(name_, "read");
    }
  }
}

}  // namespace slimo::can
