// SLCAN: the Lawicel ASCII framing of CAN frames over a serial line (first the LAWICEL CAN232
// and CANUSB adapters; now the Linux kernel's slcan line discipline behind can-utils' slcand,
// python-can's `slcan` interface and USB adapters such as the CANable). One frame or command
// per line, ended by a carriage return:
//
//   tIIILDD..\r           standard data frame: 3 hex digits of id, DLC 0-8, 2 hex per byte
//   TIIIIIIIILDD..\r      extended data frame: 8 hex digits of id
//   rIIIL\r  RIIIIIIIIL\r remote frames (the DLC is the requested length, no data)
//   O C L Sn sxxyy V v N Zn F   open, close, listen-only, bit rate n (0-8: 10 k .. 1 M),
//                          bit timing registers, versions, serial number, time stamps
//                          on/off, status flags
//
// A device answers a command with \r (done) or BEL (\a, refused), a sent frame with z\r
// (standard) or Z\r (extended); the kernel and python-can skip such lines. We write upper-case
// hex (as the kernel and python-can do) and read either case. With time stamps on (Z1) a
// device appends 4 hex digits, milliseconds modulo 60000, after the data; the decoder accepts
// them (no range check) and reports them, so the longest line it accepts is 31 characters
// with the \r (27 without a time stamp). CAN FD lines (d, D, b, B) are refused as unknown.
//
// Firmware code: no heap, no exceptions, bounded loops, the same on host and target. The host's
// SLCAN transport (can/slcan_bus.hpp) uses this codec too.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "firmware/protocol/can_frame.hpp"

namespace slimo::firmware::protocol {

inline constexpr std::size_t kSlcanMaxFrameLine = 27;  // "T" + 8 + 1 + 16 + "\r"
inline constexpr std::size_t kSlcanMaxLine = 31;       // the same with a 4-digit time stamp
inline constexpr char kSlcanAck = '\r';                // a command carried out
inline constexpr char kSlcanNack = '\a';               // BEL: a command or frame refused

// Writes f as one line with its trailing \r into out; returns its length, or 0 (nothing
// written) when out is too small or f is not a well-formed data or remote frame (error frames
// have no SLCAN form). The second form appends a Z1 time stamp (milliseconds, 4 hex digits).
[[nodiscard]] std::size_t encode_slcan(const CanFrame& f, std::span<char> out);
[[nodiscard]] std::size_t encode_slcan(const CanFrame& f, std::uint16_t timestamp_ms,
                                       std::span<char> out);

enum class SlcanKind : std::uint8_t {
  Frame = 0,     // t, T, r, R
  Command = 1,   // what a host sends a device: O, C, L, Sn, s.., V, v, N, Zn, F
  Reply = 2,     // what a device sends back: z, Z (frame sent), Vhhss, vhhss, Nxxxx, Fxx
  Bell = 3,      // a lone BEL: the device refused the last command
  Rejected = 4,  // not a line of the protocol, see reason
};

enum class SlcanCommand : std::uint8_t {
  Open = 0,             // O: open the channel
  Close = 1,            // C: close it
  ListenOnly = 2,       // L: open it receive-only
  Bitrate = 3,          // Sn: argument n, 0..8 = 10, 20, 50, 100, 125, 250, 500, 800 k, 1 M
  BitTiming = 4,        // sxxyy or sxxyyzz: argument the registers (hex)
  Version = 5,          // V: hardware and software version
  FirmwareVersion = 6,  // v: firmware version (some adapters)
  SerialNumber = 7,     // N
  Timestamps = 8,       // Zn: argument 0 (off) or 1 (on)
  StatusFlags = 9,      // F
};

// Why a line was refused (stable codes, append only).
enum class SlcanReject : std::uint8_t {
  EmptyLine = 0,       // a bare \r: a device's ack, or a host clearing the line
  LineTooLong = 1,     // more than kSlcanMaxLine characters with the \r; skipped to the next \r
  UnknownCommand = 2,  // the first character names no frame, command or reply
  BadHex = 3,          // not a hex digit where the id, a data byte or the time stamp must be
  WrongLength = 4,     // the line's length does not fit its DLC (with or without time stamp)
  DlcTooLarge = 5,     // a DLC digit above 8 (9, or an FD length code A-F)
  IdOutOfRange = 6,    // a standard id above 0x7FF or an extended one above 0x1FFFFFFF
  BadArgument = 7,     // a command with an argument it does not take (S9, Z2, O1, s12)
};
inline constexpr std::size_t kSlcanRejectCount = 8;

// One completed line. Only the members of its kind are meaningful; the others keep their
// defaults.
struct SlcanLine {
  SlcanKind kind = SlcanKind::Rejected;
  SlcanReject reason = SlcanReject::EmptyLine;  // Rejected
  CanFrame frame{};                             // Frame (data beyond length and RTR data are 0)
  bool has_timestamp = false;                   // Frame: a Z1 time stamp followed the data
  std::uint16_t timestamp_ms = 0;
  SlcanCommand command = SlcanCommand::Open;  // Command
  std::uint32_t argument = 0;                 // Command: Sn's n, Zn's n, s's registers
  char letter = '\0';                         // Command, Reply: the line's first character
};

// The line whose characters (without the terminating \r) are `content`.
[[nodiscard]] SlcanLine parse_slcan_line(std::span<const char> content);

struct SlcanCounters {
  std::uint32_t frames = 0;
  std::uint32_t commands = 0;
  std::uint32_t replies = 0;
  std::uint32_t bells = 0;
  std::array<std::uint32_t, kSlcanRejectCount> rejected{};  // by SlcanReject
  [[nodiscard]] std::uint32_t rejected_count(SlcanReject r) const {
    return rejected[static_cast<std::size_t>(r)];
  }
  [[nodiscard]] std::uint32_t rejected_total() const;
};

// Splits a byte stream into lines. A line ends at \r, or at BEL (as in the kernel's driver: a
// lone BEL is SlcanKind::Bell); a \n where a line begins (after \r) is ignored. A line longer
// than the buffer is refused as LineTooLong at its \r, and decoding resumes after it.
class SlcanDecoder {
 public:
  // The line this byte completed, if it completed one.
  [[nodiscard]] std::optional<SlcanLine> feed(char byte);
  // Feeds bytes up to and including the first that completes a line: returns how many were
  // consumed (all when none completed one) and sets line to that line (or to nothing).
  [[nodiscard]] std::size_t feed(std::span<const char> bytes, std::optional<SlcanLine>& line);
  // Drops a partial line (the counters stay).
  void reset();
  [[nodiscard]] const SlcanCounters& counters() const { return counters_; }

 private:
  SlcanLine count(const SlcanLine& line);
  std::array<char, kSlcanMaxLine - 1> buffer_{};  // a line's characters without the \r
  std::size_t length_ = 0;
  bool overflow_ = false;  // the line in progress is too long: skip to its end
  SlcanCounters counters_{};
};

// What a node reports in the replies to V, v, N and F.
struct SlcanIdentity {
  std::uint8_t hardware_version = 1;  // V and v: two decimal digits each (0..99)
  std::uint8_t software_version = 0;
  std::uint16_t serial_number = 0;  // N: four hex digits
  std::uint8_t status_flags = 0;    // F: two hex digits (Lawicel's error flags)
};

// The answer a node (a device) sends back for a line it received, into out; returns its length
// (0: send nothing, or out too small). `ok` says whether the node carried the line out:
//   command  ok: \r, or Vhhss\r, vhhss\r, Nxxxx\r, Fxx\r for the queries; refused: BEL
//   frame    ok: z\r (standard) or Z\r (extended), as a CANUSB does; refused: BEL
//   rejected BEL, except an empty line
//   an empty line, a reply or a BEL: nothing (answering those would loop between two nodes)
[[nodiscard]] std::size_t encode_slcan_reply(const SlcanLine& line, bool ok,
                                             const SlcanIdentity& identity, std::span<char> out);

}  // namespace slimo::firmware::protocol
