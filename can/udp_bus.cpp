#include "can/udp_bus.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <msgpack.hpp>

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;
constexpr std::size_t kOwnMemory = 256;  // datagrams remembered to recognise our own echo
// python-can's frame is about 200 bytes; a datagram longer than this is no frame of its. The
// receive buffer is larger, so that such a datagram is seen whole and counted as too long.
constexpr std::size_t kLargestDatagram = 512;

[[noreturn]] void fail(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

std::uint16_t port_of(const std::string& text, const std::string& whole) {
  try {
    std::size_t used = 0;
    const unsigned long p = std::stoul(text, &used);
    if (used == text.size() && p > 0 && p <= 65535) {
      return static_cast<std::uint16_t>(p);
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(fmt::format("udp:{}: '{}' is not a port (1..65535)", whole, text));
}

// The value of key in the map, of any type; null when absent.
const msgpack::object* value_of(const msgpack::object_map& map, std::string_view key) {
  for (std::uint32_t k = 0; k < map.size; ++k) {
    const msgpack::object& name = map.ptr[k].key;
    if (name.type == msgpack::type::STR &&
        std::string_view(name.via.str.ptr, name.via.str.size) == key) {
      return &map.ptr[k].val;
    }
  }
  return nullptr;
}

struct Bool {
  static constexpr auto type = msgpack::type::BOOLEAN;
};
struct Unsigned {
  static constexpr auto type = msgpack::type::POSITIVE_INTEGER;
};
struct Bin {
  static constexpr auto type = msgpack::type::BIN;
};

// The value of key, which must be there with T's msgpack type; `status` says what was wrong
// when not (the first problem stays).
template <typename T>
const msgpack::object* field(const msgpack::object_map& map, std::string_view key,
                             DatagramStatus& status) {
  const msgpack::object* v = value_of(map, key);
  if (v != nullptr && v->type == T::type) {
    return v;
  }
  if (status == DatagramStatus::Accepted) {
    status = v == nullptr ? DatagramStatus::MissingKey : DatagramStatus::WrongType;
  }
  return nullptr;
}

// The sender's time, a float in python-can (a compact encoder may write a whole one as an
// integer); 0 when absent.
std::int64_t timestamp_us(const msgpack::object_map& map) {
  const msgpack::object* v = value_of(map, "timestamp");
  if (v == nullptr) {
    return 0;
  }
  switch (v->type) {
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64:
      return std::isfinite(v->via.f64) && std::abs(v->via.f64) < 1e12
                 ? static_cast<std::int64_t>(std::llround(v->via.f64 * 1e6))
                 : 0;
    case msgpack::type::POSITIVE_INTEGER:
      return v->via.u64 < 1000000000000ULL ? static_cast<std::int64_t>(v->via.u64) * 1000000 : 0;
    default:
      return 0;
  }
}

bool flag(const msgpack::object_map& map, std::string_view key, DatagramStatus& status) {
  const msgpack::object* o = field<Bool>(map, key, status);
  return o != nullptr && o->via.boolean;
}

// The frame a python-can map holds, or why it holds none.
DatagramStatus frame_of(const msgpack::object_map& map, BusFrame& f) {
  auto status = DatagramStatus::Accepted;
  const msgpack::object* id = field<Unsigned>(map, "arbitration_id", status);
  const msgpack::object* dlc = field<Unsigned>(map, "dlc", status);
  const msgpack::object* data = field<Bin>(map, "data", status);
  f.frame.extended = flag(map, "is_extended_id", status);
  f.frame.remote = flag(map, "is_remote_frame", status);
  f.frame.error = flag(map, "is_error_frame", status);
  // is_fd is optional (older python-can writes none); when present it must be false.
  const msgpack::object* fd = value_of(map, "is_fd");
  if (status != DatagramStatus::Accepted) {
    return status;
  }
  if (fd != nullptr && fd->type != msgpack::type::BOOLEAN) {
    return DatagramStatus::WrongType;
  }
  if (fd != nullptr && fd->via.boolean) {
    return DatagramStatus::FdFrame;
  }
  if (dlc->via.u64 > fw::kMaxDataLength) {
    return DatagramStatus::DlcTooLarge;
  }
  if (data->via.bin.size > fw::kMaxDataLength) {
    return DatagramStatus::DataTooLong;
  }
  if (!f.frame.remote && data->via.bin.size != dlc->via.u64) {
    return DatagramStatus::DlcDataMismatch;
  }
  if (id->via.u64 > fw::kExtendedIdMask) {
    return DatagramStatus::IdOutOfRange;
  }
  f.frame.id = static_cast<std::uint32_t>(id->via.u64);
  f.frame.length = static_cast<std::uint8_t>(dlc->via.u64);
  std::memcpy(f.frame.data.data(), data->via.bin.ptr, data->via.bin.size);
  f.time_us = timestamp_us(map);
  // What is left for a frame to be ill-formed: a standard identifier above 11 bits.
  return fw::well_formed(f.frame) ? DatagramStatus::Accepted : DatagramStatus::IdOutOfRange;
}

}  // namespace

UdpAddress parse_udp_address(const std::string& text) {
  UdpAddress a;
  if (text.empty()) {
    a.group = kUdpMulticastIPv4;
  } else if (text.front() == '[') {  // [v6]:port
    const auto close = text.find(']');
    if (close == std::string::npos) {
      throw std::invalid_argument(fmt::format("udp:{}: missing ']'", text));
    }
    a.group = text.substr(1, close - 1);
    if (close + 1 < text.size()) {
      if (text[close + 1] != ':') {
        throw std::invalid_argument(fmt::format("udp:{}: write [GROUP]:PORT", text));
      }
      a.port = port_of(text.substr(close + 2), text);
    }
  } else if (std::count(text.begin(), text.end(), ':') > 1) {
    a.group = text;  // a bare IPv6 group
  } else {
    const auto colon = text.find(':');
    a.group = text.substr(0, colon);
    if (colon != std::string::npos) {
      a.port = port_of(text.substr(colon + 1), text);
    }
  }
  in6_addr v6{};
  in_addr v4{};
  a.ipv6 = inet_pton(AF_INET6, a.group.c_str(), &v6) == 1;
  const bool multicast =
      a.ipv6 ? v6.s6_addr[0] == 0xFF
             : inet_pton(AF_INET, a.group.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 28) == 0xE;
  if (!multicast) {
    throw std::invalid_argument(
        fmt::format("udp:{}: '{}' is not an IPv4 or IPv6 multicast group", text, a.group));
  }
  return a;
}

std::vector<std::uint8_t> encode_datagram(const BusFrame& f) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(11);
  p.pack("timestamp");
  p.pack_double(static_cast<double>(f.time_us) * 1e-6);  // always float64, as python's
  p.pack("arbitration_id");
  p.pack(f.frame.id);
  p.pack("is_extended_id");
  p.pack(f.frame.extended);
  p.pack("is_remote_frame");
  p.pack(f.frame.remote);
  p.pack("is_error_frame");
  p.pack(f.frame.error);
  p.pack("channel");
  p.pack_nil();
  p.pack("dlc");
  p.pack(f.frame.length);
  p.pack("data");
  const std::uint32_t carried = f.frame.remote ? 0U : f.frame.length;  // RTR carries no data
  p.pack_bin(carried);
  p.pack_bin_body(reinterpret_cast<const char*>(f.frame.data.data()), carried);
  for (const char* key : {"is_fd", "bitrate_switch", "error_state_indicator"}) {
    p.pack(key);
    p.pack(false);
  }
  return {buffer.data(), buffer.data() + buffer.size()};
}

std::uint64_t RefusedDatagrams::total() const {
  std::uint64_t n = 0;
  for (const std::uint64_t c : by_status) {
    n += c;
  }
  return n;
}

std::vector<TransportRefusal> RefusedDatagrams::by_reason() const {
  std::vector<TransportRefusal> v;
  for (const auto& e : EnumNames<DatagramStatus>::entries) {
    if (e.value != DatagramStatus::Accepted) {
      v.push_back({e.name, by_status[static_cast<std::size_t>(e.value)]});
    }
  }
  return v;
}

DatagramStatus decode_datagram(const std::uint8_t* bytes, std::size_t size, BusFrame& out) {
  if (size > kLargestDatagram) {
    return DatagramStatus::TooLong;
  }
  msgpack::object_handle handle;
  try {
    handle = msgpack::unpack(reinterpret_cast<const char*>(bytes), size);
  } catch (const std::exception&) {
    return DatagramStatus::NotMsgpack;  // msgpack-c throws on bytes that are no object
  }
  const msgpack::object& root = handle.get();
  if (root.type != msgpack::type::MAP) {
    return DatagramStatus::NotMap;
  }
  BusFrame f;
  const DatagramStatus status = frame_of(root.via.map, f);
  if (status == DatagramStatus::Accepted) {
    out = f;
  }
  return status;
}

UdpMulticastBus::UdpMulticastBus(const UdpAddress& a) {
  const int family = a.ipv6 ? AF_INET6 : AF_INET;
  socket_ = ::socket(family, SOCK_DGRAM, 0);
  if (socket_ < 0) {
    fail("udp: socket");
  }
  const int on = 1;
  const int hops = 1;  // python-can: TTL 1, the local network only
  ::setsockopt(socket_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
  if (a.ipv6) {
    sockaddr_in6 local{};
    local.sin6_family = AF_INET6;
    local.sin6_port = htons(a.port);
    local.sin6_addr = in6addr_any;
    ipv6_mreq join{};
    inet_pton(AF_INET6, a.group.c_str(), &join.ipv6mr_multiaddr);
    if (::bind(socket_, reinterpret_cast<sockaddr*>(&local), sizeof(local)) != 0 ||
        ::setsockopt(socket_, IPPROTO_IPV6, IPV6_JOIN_GROUP, &join, sizeof(join)) != 0 ||
        ::setsockopt(socket_, IPPROTO_IPV6, IPV6_MULTICAST_HOPS, &hops, sizeof(hops)) != 0) {
      fail(fmt::format("udp:[{}]:{}", a.group, a.port));
    }
    sockaddr_in6 to = local;
    to.sin6_addr = join.ipv6mr_multiaddr;
    destination_.assign(reinterpret_cast<std::uint8_t*>(&to),
                        reinterpret_cast<std::uint8_t*>(&to) + sizeof(to));
  } else {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = htons(a.port);
    local.sin_addr.s_addr = htonl(INADDR_ANY);
    ip_mreq join{};
    inet_pton(AF_INET, a.group.c_str(), &join.imr_multiaddr);
    join.imr_interface.s_addr = htonl(INADDR_ANY);
    const auto ttl = static_cast<unsigned char>(hops);
    if (::bind(socket_, reinterpret_cast<sockaddr*>(&local), sizeof(local)) != 0 ||
        ::setsockopt(socket_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof(join)) != 0 ||
        ::setsockopt(socket_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl)) != 0) {
      fail(fmt::format("udp:{}:{}", a.group, a.port));
    }
    sockaddr_in to = local;
    to.sin_addr = join.imr_multiaddr;
    destination_.assign(reinterpret_cast<std::uint8_t*>(&to),
                        reinterpret_cast<std::uint8_t*>(&to) + sizeof(to));
  }
}

UdpMulticastBus::~UdpMulticastBus() {
  if (socket_ >= 0) {
    ::close(socket_);
  }
}

void UdpMulticastBus::send(const BusFrame& f) {
  std::vector<std::uint8_t> datagram = encode_datagram(f);
  if (::sendto(socket_, datagram.data(), datagram.size(), 0,
               reinterpret_cast<const sockaddr*>(destination_.data()),
               static_cast<socklen_t>(destination_.size())) < 0) {
    fail("udp: sendto");
  }
  sent_.push_back(std::move(datagram));
  if (sent_.size() > kOwnMemory) {
    sent_.pop_front();
  }
}

bool UdpMulticastBus::own(const std::uint8_t* bytes, std::size_t size) {
  const auto it = std::find_if(sent_.begin(), sent_.end(), [&](const auto& d) {
    return d.size() == size && std::equal(d.begin(), d.end(), bytes);
  });
  if (it == sent_.end()) {
    return false;
  }
  sent_.erase(it);
  return true;
}

bool UdpMulticastBus::receive(BusFrame& out, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint8_t buffer[kLargestDatagram + 1];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{socket_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(0, left.count())));
    if (ready < 0 && errno != EINTR) {
      fail("udp: poll");
    }
    if (ready <= 0) {
      return false;
    }
    // MSG_TRUNC: the datagram's real length, however much of it the buffer holds.
    const ssize_t n = ::recv(socket_, buffer, sizeof(buffer), MSG_TRUNC);
    if (n < 0) {
      continue;
    }
    const auto size = static_cast<std::size_t>(n);
    if (size <= kLargestDatagram && own(buffer, size)) {
      continue;  // our own datagram, looped back
    }
    BusFrame f;
    const DatagramStatus status = decode_datagram(buffer, size, f);
    if (status != DatagramStatus::Accepted) {
      ++refused_.by_status[static_cast<std::size_t>(status)];
      continue;
    }
    out = f;
    return true;
  }
}

}  // namespace slimo::can
