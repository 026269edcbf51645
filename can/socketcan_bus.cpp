#include "can/socketcan_bus.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;
// A full tx queue drains within milliseconds at any bitrate; longer means nobody acknowledges.
constexpr std::chrono::milliseconds kSendTimeout{1000};

std::system_error socket_error(const std::string& interface, const std::string& what) {
  return {errno, std::generic_category(), fmt::format("socketcan:{}: {}", interface, what)};
}

can_frame to_kernel(const fw::CanFrame& f) {
  can_frame k{};
  k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0U) | (f.remote ? CAN_RTR_FLAG : 0U);
  k.can_dlc = f.length;
  if (!f.remote) {
    std::copy_n(f.data.begin(), f.length, k.data);
  }
  return k;
}

fw::CanFrame from_kernel(const can_frame& k) {
  fw::CanFrame f;
  f.error = (k.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (k.can_id & CAN_EFF_FLAG) != 0;
  f.remote = !f.error && (k.can_id & CAN_RTR_FLAG) != 0;
  f.id = k.can_id & (f.error ? CAN_ERR_MASK : f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  f.length = std::min<std::uint8_t>(k.can_dlc, fw::kMaxDataLength);
  if (!f.remote) {
    std::copy_n(k.data, f.length, f.data.begin());
  }
  return f;
}

// The receive timestamp the kernel attached (SO_TIMESTAMPNS); 0 if it attached none.
std::int64_t timestamp_us(msghdr& message) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec t{};
      std::memcpy(&t, CMSG_DATA(c), sizeof(t));
      return static_cast<std::int64_t>(t.tv_sec) * 1000000 + t.tv_nsec / 1000;
    }
  }
  return 0;
}

}  // namespace

bool reports_bus_off(const fw::CanFrame& f) {
  return f.error && (f.id & CAN_ERR_BUSOFF) != 0;
}

SocketCanBus::SocketCanBus(const std::string& interface, const std::vector<IdFilter>& filters)
    : interface_(interface) {
  socket_.fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (socket_.fd < 0) {
    throw socket_error(interface_,
                       errno == EAFNOSUPPORT
                           ? "socket(PF_CAN): this kernel has no AF_CAN (load the can and "
                             "can-raw modules)"
                           : "socket(PF_CAN)");
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
  if (address.can_ifindex == 0) {
    throw socket_error(
        interface_,
        "no such network interface (create it, e.g. ip link add dev vcan0 type vcan; or the "
        "kernel may lack AF_CAN)");
  }
  const int on = 1;
  if (::setsockopt(socket_.fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0) {
    throw socket_error(interface_, "SO_TIMESTAMPNS");
  }
  set_filters(filters);
  set_error_frames(true);
  if (::bind(socket_.fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
    throw socket_error(interface_, "bind");
  }
}

SocketCanBus::Socket::~Socket() {
  if (fd >= 0) {
    ::close(fd);
  }
}

void SocketCanBus::set_filters(const std::vector<IdFilter>& filters) {
  std::vector<can_filter> kernel;
  for (const IdFilter& f : filters) {
    // The format bit is always compared, so an 11-bit filter never matches a 29-bit id.
    const canid_t format = f.extended ? CAN_EFF_FLAG : 0U;
    kernel.push_back({f.id | format, f.mask | CAN_EFF_FLAG});
  }
  if (kernel.empty()) {
    kernel.push_back({0, 0});  // the kernel's default: everything
  }
  if (::setsockopt(socket_.fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel.data(),
                   static_cast<socklen_t>(kernel.size() * sizeof(can_filter))) != 0) {
    throw socket_error(interface_, "CAN_RAW_FILTER");
  }
}

void SocketCanBus::set_error_frames(bool on) {
  const can_err_mask_t mask = on ? CAN_ERR_MASK : 0U;
  if (::setsockopt(socket_.fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
    throw socket_error(interface_, "CAN_RAW_ERR_FILTER");
  }
}

bool SocketCanBus::wait(short events, std::chrono::milliseconds timeout) const {
  pollfd p{socket_.fd, events, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(0, timeout.count())));
  if (ready < 0 && errno != EINTR) {
    throw socket_error(interface_, "poll");
  }
  if (ready > 0 && (p.revents & (POLLERR | POLLNVAL)) != 0) {
    throw std::runtime_error(fmt::format("socketcan:{}: the interface went away", interface_));
  }
  return ready > 0;
}

void SocketCanBus::send(const BusFrame& f) {
  if (f.frame.error || !fw::well_formed(f.frame)) {
    throw std::invalid_argument(fmt::format(
        "socketcan:{}: only well-formed data and remote frames can be sent", interface_));
  }
  const can_frame k = to_kernel(f.frame);
  // Non-blocking: ENOBUFS/EAGAIN mean the interface's tx queue is full, which poll() does not
  // always show; retry every millisecond until it drains or the timeout passes.
  const auto deadline = std::chrono::steady_clock::now() + kSendTimeout;
  while (::write(socket_.fd, &k, sizeof(k)) != static_cast<ssize_t>(sizeof(k))) {
    if ((errno != ENOBUFS && errno != EAGAIN) || std::chrono::steady_clock::now() > deadline) {
      throw socket_error(interface_, "write");
    }
    (void)wait(POLLOUT, std::chrono::milliseconds(1));  // room or not: write again
  }
}

bool SocketCanBus::receive(BusFrame& out, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (!wait(POLLIN, left)) {
      return false;
    }
    can_frame k{};
    iovec data{&k, sizeof(k)};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr message{};
    message.msg_iov = &data;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(socket_.fd, &message, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof(k))) {
      out = {timestamp_us(message), from_kernel(k)};
      return true;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      throw socket_error(interface_, "recvmsg");
    }
  }
}

}  // namespace slimo::can
