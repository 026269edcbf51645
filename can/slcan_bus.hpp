// The CAN bus tunnelled over a byte stream in the SLCAN (Lawicel ASCII) framing, as slcand and
// python-can's `slcan` interface speak it (firmware/protocol/slcan.hpp, the firmware's own
// codec): to the drive's firmware running in QEMU behind its UART (`-serial
// tcp:127.0.0.1:PORT,server=on,wait=on`), or to a serial device (a pty, a USB SLCAN adapter).
//
//   slcan:tcp:HOST:PORT  (slcan:tcp:[IPV6]:PORT)  a TCP client of the serial port's server;
//                        connecting retries for a bounded time while the server starts;
//                        TCP_NODELAY, since the SIL's lockstep waits on every frame
//   slcan:PATH[@BAUD]    a character device opened O_NOCTTY, raw (cfmakeraw), at BAUD
//                        (115200 by default) when it is a real tty; a pty keeps its speed
//
// This end plays the host: on open it sends what the kernel's slcan driver and python-can send
// to set a channel up, C\r S8\r O\r (1 Mbit/s, the protocol's bit rate), and C\r when it is
// destroyed. That is harmless to every peer: a device (or the firmware) answers \r or BEL, and
// the kernel and python-can ignore lines that are not frames. Lines from the peer that are not
// frames (the \r and z\r/Z\r acks, BEL, replies, commands of a peer that is a host too) are
// skipped without counting as errors; malformed lines are counted (malformed()) and dropped.
// A received frame is stamped with the host's CLOCK_REALTIME when its line was read (as the
// socketcan bus stamps with the kernel's receive time); a Z1 time stamp is not used.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include "can/can_bus.hpp"
#include "firmware/protocol/slcan.hpp"

namespace slimo::can {

struct SlcanEndpoint {
  bool tcp = false;
  std::string host;             // tcp: a name, an IPv4 or an IPv6 literal (without brackets)
  std::uint16_t port = 0;       // tcp
  std::string path;             // a device
  std::uint32_t baud = 115200;  // a device that is a real tty
};

// What follows "slcan:" in --bus: "tcp:HOST:PORT", "tcp:[IPV6]:PORT" or "PATH[@BAUD]"; throws
// std::invalid_argument naming the problem.
[[nodiscard]] SlcanEndpoint parse_slcan_endpoint(const std::string& text);

struct SlcanOptions {
  bool open_channel = true;       // send C\r S<bitrate_code>\r O\r on open and C\r at the end
  std::uint8_t bitrate_code = 8;  // Sn: 8 = 1 Mbit/s
  std::chrono::milliseconds connect_timeout{5000};  // tcp: retry while nobody listens yet
};

class SlcanBus final : public CanBus {
 public:
  // Connects or opens the endpoint; throws std::runtime_error (std::system_error) naming it.
  explicit SlcanBus(const SlcanEndpoint& endpoint, const SlcanOptions& options = {});
  // Adopts an open descriptor (the master of a pty, a connected socket), made raw if it is a
  // tty and non-blocking; it is closed with the bus. name appears in error messages.
  SlcanBus(int fd, std::string name, const SlcanOptions& options = {});
  ~SlcanBus() override;

  // Writes the frame's line whole; throws std::invalid_argument for an error frame or one that
  // is not well formed, std::system_error when the stream fails or stays full for a second.
  void send(const BusFrame& f) override;
  // The next frame the peer sent; throws std::runtime_error when the peer has gone.
  bool receive(BusFrame& out, std::chrono::milliseconds timeout) override;

  // Every line the peer sent, by kind and rejection reason.
  [[nodiscard]] const firmware::protocol::SlcanCounters& counters() const {
    return decoder_.counters();
  }
  // Lines refused as malformed (empty lines, the acks, are not counted).
  [[nodiscard]] std::uint64_t malformed() const;
  // Lines skipped that are neither frames nor errors: acks, replies, BELs, commands.
  [[nodiscard]] std::uint64_t skipped() const;
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] int descriptor() const { return fd_; }  // for poll() and socket options

 private:
  void start();
  void write_all(std::span<const char> bytes);
  [[nodiscard]] bool wait(short events, std::chrono::milliseconds timeout) const;
  int fd_ = -1;
  bool socket_ = false;  // send() with MSG_NOSIGNAL: a closed peer is an error, not SIGPIPE
  std::string name_;
  SlcanOptions options_;
  firmware::protocol::SlcanDecoder decoder_;
  std::array<char, 4096> input_{};
  std::size_t begin_ = 0;  // unread bytes are input_[begin_, end_)
  std::size_t end_ = 0;
  std::int64_t read_time_us_ = 0;  // when the bytes in input_ were read
};

}  // namespace slimo::can
