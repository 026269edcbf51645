// The STM32F405's bxCAN (CAN1, RM0090 chapter 32) as the drive's CAN link: classic frames at
// 1 Mbit/s, the acceptance filter passing this node's identifiers only (id = node * 32 +
// command, protocol.toml: a 32-bit mask on the 11-bit identifier's node bits, data frames),
// received frames from FIFO 0, frames to send through the three transmit mailboxes in the order
// they were queued (TXFP), a queue in front of them, and the controller's state (error
// counters, bus-off, FIFO overruns) for the heartbeat. Polled by the main loop, never waiting
// but in start(), whose waits for the controller's acknowledgements are bounded.
//
// A template over the register access (hal/cortex_m/register_block.hpp): MemoryMapped at
// 0x4000_6400 on the board, the register-level model of tests/hal/ on the host.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace bxcan {
inline constexpr std::uintptr_t kCan1 = 0x40006400;
// Control and status (RM0090 32.9.2).
inline constexpr std::uint32_t kMcr = 0x000;
inline constexpr std::uint32_t kMsr = 0x004;
inline constexpr std::uint32_t kTsr = 0x008;
inline constexpr std::uint32_t kRf0r = 0x00C;
inline constexpr std::uint32_t kIer = 0x014;
inline constexpr std::uint32_t kEsr = 0x018;
inline constexpr std::uint32_t kBtr = 0x01C;
inline constexpr std::uint32_t kMcrInrq = 1U << 0U;   // initialization request
inline constexpr std::uint32_t kMcrSleep = 1U << 1U;  // sleep request (set at reset)
inline constexpr std::uint32_t kMcrTxfp = 1U << 2U;   // transmit in request order
inline constexpr std::uint32_t kMcrAbom = 1U << 6U;   // automatic bus-off recovery
inline constexpr std::uint32_t kMsrInak = 1U << 0U;
inline constexpr std::uint32_t kMsrSlak = 1U << 1U;
inline constexpr std::uint32_t kTsrTme0 = 1U << 26U;  // mailbox 0 empty; 1, 2 the next bits
inline constexpr std::uint32_t kRf0rFmp = 3U << 0U;   // messages pending in FIFO 0
inline constexpr std::uint32_t kRf0rFovr = 1U << 4U;  // overrun (write 1 to clear)
inline constexpr std::uint32_t kRf0rRfom = 1U << 5U;  // release the oldest message
inline constexpr std::uint32_t kEsrBoff = 1U << 2U;
inline constexpr std::uint32_t kIerTme = 1U << 0U;      // a mailbox emptied: CAN1_TX (IRQ 19)
inline constexpr std::uint32_t kIerFmp0 = 1U << 1U;     // a message in FIFO 0: CAN1_RX0 (IRQ 20)
inline constexpr std::uint32_t kTsrRqcp = 0x00010101U;  // RQCP0..2: a request completed
inline constexpr int kTxIrq = 19;
inline constexpr int kRx0Irq = 20;
// Mailboxes (32.9.3): transmit k at 0x180 + 16 k, FIFO 0's output at 0x1B0.
inline constexpr std::uint32_t kTxMailbox = 0x180;
inline constexpr std::uint32_t kMailboxStride = 0x10;
inline constexpr std::uint32_t kRxFifo0 = 0x1B0;
inline constexpr std::uint32_t kIr = 0x0;   // identifier: STID 31..21, EXID 31..3, IDE, RTR, TXRQ
inline constexpr std::uint32_t kDtr = 0x4;  // DLC 3..0
inline constexpr std::uint32_t kDlr = 0x8;  // data bytes 0..3, byte 0 lowest
inline constexpr std::uint32_t kDhr = 0xC;  // data bytes 4..7
inline constexpr std::uint32_t kIrTxrq = 1U << 0U;
inline constexpr std::uint32_t kIrRtr = 1U << 1U;
inline constexpr std::uint32_t kIrIde = 1U << 2U;
// Filters (32.9.4): bank i's two registers at 0x240 + 8 i.
inline constexpr std::uint32_t kFmr = 0x200;
inline constexpr std::uint32_t kFm1r = 0x204;   // 0: mask mode
inline constexpr std::uint32_t kFs1r = 0x20C;   // 1: one 32-bit filter
inline constexpr std::uint32_t kFfa1r = 0x214;  // 0: to FIFO 0
inline constexpr std::uint32_t kFa1r = 0x21C;   // 1: active
inline constexpr std::uint32_t kFilterBank0 = 0x240;
inline constexpr std::uint32_t kFmrFinit = 1U << 0U;
}  // namespace bxcan

// The bit timing: bit rate = f_APB1 / (BRP + 1) / (1 + (TS1 + 1) + (TS2 + 1)). The board's
// 42 MHz over 3 is 14 time quanta of a 1 Mbit/s bit, sampled at 12 of 14 (86 %, CiA 301's
// 87.5 % within a quantum), the resynchronisation jump 1 quantum.
struct BitTiming {
  std::uint32_t brp = 2, ts1 = 10, ts2 = 1, sjw = 0;  // register values (each one less)
  [[nodiscard]] constexpr std::uint32_t btr() const {
    return brp | (ts1 << 16U) | (ts2 << 20U) | (sjw << 24U);
  }
};

struct CanLinkStatus {
  std::uint32_t tx_error_count = 0, rx_error_count = 0;
  bool bus_off = false;
  std::uint32_t fifo_overruns = 0;    // frames the controller lost (FIFO 0 full)
  std::uint32_t queue_overflows = 0;  // frames this side could not queue
};

enum class CanStart { Started, NoInitAck, NoNormalAck };

template <cortex_m::RegisterBlock R>
class BxCan {
 public:
  static constexpr std::size_t kQueue = 32;  // a step's answers and then some
  // The acknowledgements start() waits for, each at most this many polls (the controller
  // leaves initialization after 11 recessive bits: 11 us at 1 Mbit/s).
  static constexpr std::uint32_t kMaxPolls = 100'000;

  explicit BxCan(R regs) : r_(regs) {}

  // Initialization mode, the bit timing, the filter for node_id, then normal mode.
  CanStart start(std::uint8_t node_id, const BitTiming& timing = {}) {
    r_.write(bxcan::kMcr, bxcan::kMcrInrq);  // out of sleep, into initialization
    if (!wait_for(bxcan::kMsrInak | bxcan::kMsrSlak, bxcan::kMsrInak)) {
      return CanStart::NoInitAck;
    }
    r_.write(bxcan::kBtr, timing.btr());
    set_filter(node_id);
    r_.write(bxcan::kMcr, bxcan::kMcrTxfp | bxcan::kMcrAbom);  // leave initialization
    return wait_for(bxcan::kMsrInak, 0U) ? CanStart::Started : CanStart::NoNormalAck;
  }

  // Queues f to be sent; false (counted) when the queue is full.
  bool send(const firmware::protocol::CanFrame& f) {
    if (count_ == kQueue) {
      ++status_.queue_overflows;
      return false;
    }
    queue_[(head_ + count_) % kQueue] = f;
    ++count_;
    return true;
  }

  // Moves queued frames into the empty mailboxes; true when any moved.
  bool poll_transmit() {
    bool moved = false;
    while (count_ > 0) {
      const std::uint32_t tsr = r_.read(bxcan::kTsr);
      std::uint32_t box = 0;
      while (box < 3 && (tsr & (bxcan::kTsrTme0 << box)) == 0U) {
        ++box;
      }
      if (box == 3) {
        break;  // all three busy: on the bus or waiting for it
      }
      load_mailbox(box, queue_[head_]);
      head_ = (head_ + 1) % kQueue;
      --count_;
      moved = true;
    }
    return moved;
  }

  // The oldest received frame, if one is pending.
  bool receive(firmware::protocol::CanFrame& f) {
    const std::uint32_t rf0r = r_.read(bxcan::kRf0r);
    if ((rf0r & bxcan::kRf0rFovr) != 0U) {
      ++status_.fifo_overruns;
      r_.write(bxcan::kRf0r, bxcan::kRf0rFovr);
    }
    if ((rf0r & bxcan::kRf0rFmp) == 0U) {
      return false;
    }
    const std::uint32_t ir = r_.read(bxcan::kRxFifo0 + bxcan::kIr);
    f = {};
    f.extended = (ir & bxcan::kIrIde) != 0U;
    f.remote = (ir & bxcan::kIrRtr) != 0U;
    f.id = f.extended ? ir >> 3U : ir >> 21U;
    f.length = static_cast<std::uint8_t>(r_.read(bxcan::kRxFifo0 + bxcan::kDtr) & 0xFU);
    if (f.length > firmware::protocol::kMaxDataLength) {
      f.length = firmware::protocol::kMaxDataLength;  // DLC 9..15 still carries 8 bytes
    }
    unpack(r_.read(bxcan::kRxFifo0 + bxcan::kDlr), 0, f);
    unpack(r_.read(bxcan::kRxFifo0 + bxcan::kDhr), 4, f);
    r_.write(bxcan::kRf0r, bxcan::kRf0rRfom);  // release it
    return true;
  }

  [[nodiscard]] bool pending() const { return count_ > 0; }
  [[nodiscard]] bool full() const { return count_ == kQueue; }
  // A received frame waits in FIFO 0.
  [[nodiscard]] bool received() const { return (r_.read(bxcan::kRf0r) & bxcan::kRf0rFmp) != 0U; }
  // A transmit mailbox is empty.
  [[nodiscard]] bool mailbox_free() const {
    return (r_.read(bxcan::kTsr) & (7U * bxcan::kTsrTme0)) != 0U;
  }

  // The interrupts that end the main loop's sleep: a received frame, and, while frames wait
  // for a mailbox, a request completed (its RQCP flags cleared first, so that only a later
  // one raises the line). The handlers disarm them (disarm()): the loop polls.
  void arm_wakeup() {
    if (count_ > 0) {
      r_.write(bxcan::kTsr, bxcan::kTsrRqcp);  // rc_w1
    }
    r_.write(bxcan::kIer, bxcan::kIerFmp0 | (count_ > 0 ? bxcan::kIerTme : 0U));
  }
  void disarm() { r_.write(bxcan::kIer, 0); }

  [[nodiscard]] CanLinkStatus status() {
    const std::uint32_t esr = r_.read(bxcan::kEsr);
    status_.tx_error_count = (esr >> 16U) & 0xFFU;
    status_.rx_error_count = esr >> 24U;
    status_.bus_off = (esr & bxcan::kEsrBoff) != 0U;
    return status_;
  }

 private:
  // Polls MSR until (MSR & mask) == value, at most kMaxPolls times.
  bool wait_for(std::uint32_t mask, std::uint32_t value) {
    for (std::uint32_t k = 0; k < kMaxPolls; ++k) {
      if ((r_.read(bxcan::kMsr) & mask) == value) {
        return true;
      }
    }
    return false;
  }

  // Bank 0, one 32-bit mask filter to FIFO 0: the identifier's node bits (STID 10..5) equal
  // node_id, a standard data frame (IDE and RTR 0); the command bits are free.
  void set_filter(std::uint8_t node_id) {
    r_.write(bxcan::kFmr, r_.read(bxcan::kFmr) | bxcan::kFmrFinit);
    r_.write(bxcan::kFa1r, r_.read(bxcan::kFa1r) & ~1U);
    r_.write(bxcan::kFm1r, r_.read(bxcan::kFm1r) & ~1U);
    r_.write(bxcan::kFs1r, r_.read(bxcan::kFs1r) | 1U);
    r_.write(bxcan::kFfa1r, r_.read(bxcan::kFfa1r) & ~1U);
    r_.write(bxcan::kFilterBank0, (static_cast<std::uint32_t>(node_id) << 5U) << 21U);
    r_.write(bxcan::kFilterBank0 + 4, (0x7E0U << 21U) | bxcan::kIrIde | bxcan::kIrRtr);
    r_.write(bxcan::kFa1r, r_.read(bxcan::kFa1r) | 1U);
    r_.write(bxcan::kFmr, r_.read(bxcan::kFmr) & ~bxcan::kFmrFinit);
  }

  void load_mailbox(std::uint32_t box, const firmware::protocol::CanFrame& f) {
    const std::uint32_t at = bxcan::kTxMailbox + box * bxcan::kMailboxStride;
    const std::uint32_t ir =
        (f.extended ? (f.id << 3U) | bxcan::kIrIde : f.id << 21U) | (f.remote ? bxcan::kIrRtr : 0U);
    r_.write(at + bxcan::kIr, ir);  // TXRQ clear while the mailbox is filled
    r_.write(at + bxcan::kDtr, f.length);
    r_.write(at + bxcan::kDlr, pack(f, 0));
    r_.write(at + bxcan::kDhr, pack(f, 4));
    r_.write(at + bxcan::kIr, ir | bxcan::kIrTxrq);
  }

  static std::uint32_t pack(const firmware::protocol::CanFrame& f, std::size_t from) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      v |= static_cast<std::uint32_t>(f.data[from + k]) << (8U * k);
    }
    return v;
  }
  static void unpack(std::uint32_t v, std::size_t from, firmware::protocol::CanFrame& f) {
    for (std::size_t k = 0; k < 4; ++k) {
      f.data[from + k] = static_cast<std::uint8_t>(v >> (8U * k));
    }
  }

  R r_;
  std::array<firmware::protocol::CanFrame, kQueue> queue_{};
  std::size_t head_ = 0, count_ = 0;
  CanLinkStatus status_{};
};

}  // namespace slimo::hal::odrive_v3
