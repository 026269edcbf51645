// A register-level model of the STM32F405's bxCAN (RM0090 chapter 32), for the host tests of
// the driver (hal/odrive_v3/bxcan.hpp): what a driver error would show on the chip shows here.
// Modelled: initialization and sleep (MCR/MSR: INRQ/INAK, SLEEP/SLAK, leaving initialization
// only on an idle bus), the bit timing (BTR written in initialization mode only), the three
// transmit mailboxes (written only when empty; TXRQ; sent by identifier, or in request order
// with TXFP; TME, RQCP, TXOK, CODE in TSR), the two receive FIFOs of three messages (FMP, FULL,
// FOVR, RFOM; RFLM chooses which message an overrun loses), the 28 filter banks in 32-bit
// scale, mask or list mode, to either FIFO (written with FINIT or the bank inactive; a 16-bit
// bank never matches here: the driver uses none), and the error state (TEC, REC, BOFF at
// TEC > 255, automatic bus-off recovery with ABOM), the interrupt enables (IER) and the two
// lines a driver wakes on: CAN1_RX0 (FMPIE0 with a message in FIFO 0) and CAN1_TX (TMEIE with
// a request completed). Not modelled: the timing of the bits, time stamps, the other
// interrupts, loop-back and silent modes, CAN2.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <vector>

#include "firmware/protocol/can_frame.hpp"
#include "hal/odrive_v3/bxcan.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class BxCanModel {
 public:
  using CanFrame = firmware::protocol::CanFrame;
  static constexpr std::uint32_t kResetMcr = 0x00010002U;  // RM0090 32.9.2: DBF, SLEEP

  // --- the register interface (hal/cortex_m/register_block.hpp) ---
  std::uint32_t read(std::uint32_t offset) {
    namespace b = hal::odrive_v3::bxcan;
    ++reads_;
    switch (offset) {
      case b::kMcr:
        return mcr_;
      case b::kMsr:
        return msr();
      case b::kTsr:
        return tsr();
      case b::kRf0r:
        return rfr(0);
      case 0x010:
        return rfr(1);
      case b::kEsr:
        return esr();
      case b::kIer:
        return ier_;
      case b::kBtr:
        return btr_;
      case b::kFmr:
        return fmr_;
      case b::kFm1r:
        return fm1r_;
      case b::kFs1r:
        return fs1r_;
      case b::kFfa1r:
        return ffa1r_;
      case b::kFa1r:
        return fa1r_;
      default:
        break;
    }
    if (offset >= b::kTxMailbox && offset < b::kTxMailbox + 3 * b::kMailboxStride) {
      const Mailbox& m = tx_[(offset - b::kTxMailbox) / b::kMailboxStride];
      return m.regs[(offset % b::kMailboxStride) / 4];
    }
    if (offset >= b::kRxFifo0 && offset < b::kRxFifo0 + 2 * b::kMailboxStride) {
      const auto& fifo = rx_[(offset - b::kRxFifo0) / b::kMailboxStride];
      return fifo.empty() ? 0U : fifo.front()[(offset % b::kMailboxStride) / 4];
    }
    if (const auto r = filter_register(offset)) {
      return filters_[*r];
    }
    throw std::out_of_range("bxCAN model: read of an unmodelled register");
  }

  void write(std::uint32_t offset, std::uint32_t v) {
    namespace b = hal::odrive_v3::bxcan;
    switch (offset) {
      case b::kMcr:
        return write_mcr(v);
      case b::kTsr:
        tsr_flags_ &= ~(v & kTsrFlagBits);
        return;  // rc_w1
      case b::kRf0r:
        return write_rfr(0, v);
      case 0x010:
        return write_rfr(1, v);
      case b::kIer:
        ier_ = v;
        return;
      case b::kBtr:
        if (initializing()) {
          btr_ = v;
        }
        return;
      case b::kFmr:
        fmr_ = v;
        return;
      case b::kFm1r:
        return write_filter_config(fm1r_, v);
      case b::kFs1r:
        return write_filter_config(fs1r_, v);
      case b::kFfa1r:
        return write_filter_config(ffa1r_, v);
      case b::kFa1r:
        fa1r_ = v & kBanksMask;
        return;
      default:
        break;
    }
    if (offset >= b::kTxMailbox && offset < b::kTxMailbox + 3 * b::kMailboxStride) {
      return write_mailbox((offset - b::kTxMailbox) / b::kMailboxStride,
                           (offset % b::kMailboxStride) / 4, v);
    }
    if (const auto r = filter_register(offset)) {
      if ((fmr_ & b::kFmrFinit) != 0U || (fa1r_ & (1U << (*r / 2))) == 0U) {
        filters_[*r] = v;
      }
      return;
    }
    throw std::out_of_range("bxCAN model: write of an unmodelled register");
  }

  // --- the bus side ---
  // A frame another node sent: filtered into a FIFO, or dropped. Only in normal mode.
  void deliver(const CanFrame& f) {
    if (mode() != Mode::Normal || bus_off_) {
      return;
    }
    const std::uint32_t ir = identifier_register(f);
    for (std::uint32_t bank = 0; bank < kBanks; ++bank) {
      if ((fa1r_ & (1U << bank)) == 0U || !matches(bank, ir)) {
        continue;
      }
      push(((ffa1r_ >> bank) & 1U) != 0U ? 1 : 0, f, ir);
      return;
    }
  }
  // The controller wins the bus for its next mailbox: the frame is sent. False if none waits.
  bool transmit_one() {
    if (mode() != Mode::Normal || bus_off_) {
      return false;
    }
    std::optional<std::size_t> next;
    for (std::size_t k = 0; k < 3; ++k) {
      if (!tx_[k].pending) {
        continue;
      }
      if (!next || before(tx_[k], tx_[*next])) {
        next = k;
      }
    }
    if (!next) {
      return false;
    }
    Mailbox& m = tx_[*next];
    sent.push_back(frame_of(m.regs[0], m.regs[1], m.regs[2], m.regs[3]));
    m.pending = false;
    m.regs[0] &= ~hal::odrive_v3::bxcan::kIrTxrq;
    tsr_flags_ |= 3U << (8U * *next);  // RQCPx, TXOKx
    return true;
  }
  void set_error_counters(std::uint32_t tec, std::uint32_t rec) {
    tec_ = tec;
    rec_ = rec;
    if (tec_ > 255) {
      bus_off_ = true;
    }
  }
  // 128 times 11 recessive bits: the controller rejoins the bus if ABOM lets it.
  void recessive_sequences_seen() {
    if (bus_off_ && (mcr_ & hal::odrive_v3::bxcan::kMcrAbom) != 0U) {
      bus_off_ = false;
      tec_ = rec_ = 0;
    }
  }

  bool bus_idle = true;         // leaving initialization needs 11 recessive bits
  std::uint32_t ack_delay = 3;  // MSR reads before INAK follows INRQ
  std::vector<CanFrame> sent;   // what the controller put on the bus, in order
  [[nodiscard]] std::uint32_t reads() const { return reads_; }
  // The interrupt lines (RM0090 32.8): what would wake a core sleeping on them.
  [[nodiscard]] bool rx0_interrupt() const {
    return (ier_ & hal::odrive_v3::bxcan::kIerFmp0) != 0U && !rx_[0].empty();
  }
  [[nodiscard]] bool tx_interrupt() const {
    return (ier_ & hal::odrive_v3::bxcan::kIerTme) != 0U && (tsr_flags_ & 0x00010101U) != 0U;
  }
  [[nodiscard]] std::size_t fifo_level(int fifo) const { return rx_[fifo].size(); }

 private:
  enum class Mode { Sleep, Initialization, Normal };
  static constexpr std::uint32_t kBanks = 28;
  static constexpr std::uint32_t kBanksMask = (1U << kBanks) - 1U;
  static constexpr std::uint32_t kTsrFlagBits = 0x000F0F0FU;  // RQCP, TXOK, ALST, TERR x3
  struct Mailbox {
    std::array<std::uint32_t, 4> regs{};  // TIxR, TDTxR, TDLxR, TDHxR
    bool pending = false;
    std::uint64_t order = 0;
  };

  [[nodiscard]] bool initializing() const { return mode() == Mode::Initialization; }
  [[nodiscard]] Mode mode() const { return mode_; }

  void write_mcr(std::uint32_t v) {
    mcr_ = v;
    polls_since_request_ = 0;
  }
  // The mode MSR shows: it follows MCR after ack_delay reads (the controller's own clock).
  std::uint32_t msr() {
    namespace b = hal::odrive_v3::bxcan;
    if (++polls_since_request_ >= ack_delay) {
      if ((mcr_ & b::kMcrInrq) != 0U) {
        mode_ = Mode::Initialization;
        if (bus_off_ && (mcr_ & b::kMcrAbom) == 0U) {
          bus_off_ = false;  // software recovery: through initialization
          tec_ = rec_ = 0;
        }
      } else if ((mcr_ & b::kMcrSleep) != 0U) {
        mode_ = Mode::Sleep;
      } else if (bus_idle) {
        mode_ = Mode::Normal;
      }
    }
    return (mode_ == Mode::Initialization ? b::kMsrInak : 0U) |
           (mode_ == Mode::Sleep ? b::kMsrSlak : 0U);
  }

  std::uint32_t tsr() const {
    std::uint32_t v = tsr_flags_;
    std::uint32_t code = 3;
    for (std::uint32_t k = 0; k < 3; ++k) {
      if (!tx_[k].pending) {
        v |= hal::odrive_v3::bxcan::kTsrTme0 << k;
        code = code == 3 ? k : code;
      }
    }
    return v | ((code & 3U) << 24U);
  }

  void write_mailbox(std::size_t box, std::size_t reg, std::uint32_t v) {
    Mailbox& m = tx_[box];
    if (m.pending) {
      return;  // a mailbox is written only while empty
    }
    m.regs[reg] = v;
    if (reg == 0 && (v & hal::odrive_v3::bxcan::kIrTxrq) != 0U) {
      m.pending = true;
      m.order = ++requests_;
      tsr_flags_ &= ~(0xFFU << (8U * box));
    }
  }

  // TXFP: in request order; else the lowest identifier first (RM0090 32.7.1).
  [[nodiscard]] bool before(const Mailbox& a, const Mailbox& b) const {
    if ((mcr_ & hal::odrive_v3::bxcan::kMcrTxfp) != 0U) {
      return a.order < b.order;
    }
    return (a.regs[0] >> 1U) < (b.regs[0] >> 1U) ||
           ((a.regs[0] >> 1U) == (b.regs[0] >> 1U) && a.order < b.order);
  }

  std::uint32_t rfr(int fifo) const {
    const std::size_t n = rx_[fifo].size();
    return static_cast<std::uint32_t>(n) | (n == 3 ? 1U << 3U : 0U) |
           (overrun_[fifo] ? 1U << 4U : 0U);
  }
  void write_rfr(int fifo, std::uint32_t v) {
    if ((v & hal::odrive_v3::bxcan::kRf0rFovr) != 0U) {
      overrun_[fifo] = false;
    }
    if ((v & hal::odrive_v3::bxcan::kRf0rRfom) != 0U && !rx_[fifo].empty()) {
      rx_[fifo].pop_front();
    }
  }
  void push(int fifo, const CanFrame& f, std::uint32_t ir) {
    std::array<std::uint32_t, 4> m{ir, f.length, 0, 0};
    for (std::size_t k = 0; k < f.length; ++k) {
      m[2 + k / 4] |= static_cast<std::uint32_t>(f.data[k]) << (8U * (k % 4));
    }
    if (rx_[fifo].size() == 3) {
      overrun_[fifo] = true;
      if ((mcr_ & (1U << 3U)) != 0U) {  // RFLM: the new message is lost
        return;
      }
      rx_[fifo].pop_back();  // else the last one is overwritten
    }
    rx_[fifo].push_back(m);
  }

  void write_filter_config(std::uint32_t& r, std::uint32_t v) const {
    if ((fmr_ & hal::odrive_v3::bxcan::kFmrFinit) != 0U) {
      r = v & kBanksMask;
    }
  }
  static std::optional<std::uint32_t> filter_register(std::uint32_t offset) {
    const std::uint32_t base = hal::odrive_v3::bxcan::kFilterBank0;
    if (offset < base || offset >= base + 8 * kBanks) {
      return std::nullopt;
    }
    return (offset - base) / 4;
  }
  [[nodiscard]] bool matches(std::uint32_t bank, std::uint32_t ir) const {
    if ((fs1r_ & (1U << bank)) == 0U) {
      return false;  // 16-bit scale: not modelled
    }
    const std::uint32_t r1 = filters_[std::size_t{2} * bank],
                        r2 = filters_[std::size_t{2} * bank + 1];
    const std::uint32_t id = ir & ~1U;  // TXRQ's bit is not compared
    if ((fm1r_ & (1U << bank)) != 0U) {
      return id == (r1 & ~1U) || id == (r2 & ~1U);  // list mode
    }
    return (id & r2) == (r1 & r2);  // mask mode: r2 is the mask
  }

  static std::uint32_t identifier_register(const CanFrame& f) {
    namespace b = hal::odrive_v3::bxcan;
    return (f.extended ? (f.id << 3U) | b::kIrIde : f.id << 21U) | (f.remote ? b::kIrRtr : 0U);
  }
  static CanFrame frame_of(std::uint32_t ir, std::uint32_t dtr, std::uint32_t dl,
                           std::uint32_t dh) {
    namespace b = hal::odrive_v3::bxcan;
    CanFrame f;
    f.extended = (ir & b::kIrIde) != 0U;
    f.remote = (ir & b::kIrRtr) != 0U;
    f.id = f.extended ? ir >> 3U : ir >> 21U;
    f.length = static_cast<std::uint8_t>(dtr & 0xFU);
    for (std::size_t k = 0; k < 8; ++k) {
      f.data[k] = static_cast<std::uint8_t>((k < 4 ? dl : dh) >> (8U * (k % 4)));
    }
    for (std::size_t k = f.length; k < 8; ++k) {
      f.data[k] = 0;
    }
    return f;
  }

  std::uint32_t esr() const {
    return (bus_off_ ? hal::odrive_v3::bxcan::kEsrBoff : 0U) | (tec_ >= 128 ? 2U : 0U) |
           (tec_ >= 96 || rec_ >= 96 ? 1U : 0U) | ((tec_ & 0xFFU) << 16U) | ((rec_ & 0xFFU) << 24U);
  }

  std::uint32_t mcr_ = kResetMcr;
  Mode mode_ = Mode::Sleep;
  std::uint32_t polls_since_request_ = 0;
  std::uint32_t btr_ = 0x01230000U;
  std::uint32_t ier_ = 0;
  std::uint32_t tsr_flags_ = 0;
  std::array<Mailbox, 3> tx_{};
  std::uint64_t requests_ = 0;
  std::array<std::deque<std::array<std::uint32_t, 4>>, 2> rx_{};
  std::array<bool, 2> overrun_{};
  std::uint32_t fmr_ = 0x2A1C0E01U, fm1r_ = 0, fs1r_ = 0, ffa1r_ = 0, fa1r_ = 0;
  std::array<std::uint32_t, std::size_t{2} * kBanks> filters_{};
  std::uint32_t tec_ = 0, rec_ = 0;
  bool bus_off_ = false;
  std::uint32_t reads_ = 0;
};

using BxCanRegisters = ModelRegisters<BxCanModel>;

}  // namespace slimo::testing
