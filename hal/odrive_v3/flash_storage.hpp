// The parameter set in a flash sector of the STM32F405 (RM0090 chapter 3, the embedded flash
// interface): sector 11 (128 KiB at 0x080E_0000, left out of the images by odrive_v3.ld) holds
// the length of the blob in its first word and the blob after it. write() unlocks the
// interface, erases the sector, programs the blob in 32-bit words and the length word last (a
// write cut short by a reset leaves an erased length, read as no set: the set's own magic and
// CRC-32 guard the rest), and locks the interface again. A hal::ParameterStorage.
//
// An erase takes 1 to 2 s (DS8626 table 40, x32 parallelism): the drive stores its set only
// while DISABLED, and `keep_alive` (the watchdog's reload) runs while the controller is busy;
// each wait is bounded, a controller that stays busy is an error.
//
// A template over the interface's registers and the sector's memory (hal/cortex_m/
// register_block.hpp): MemoryMapped at 0x4002_3C00 and at the sector on the board, the model
// of tests/hal/ on the host.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace flash {
inline constexpr std::uintptr_t kInterface = 0x40023C00;
inline constexpr std::uintptr_t kSector11 = 0x080E0000;
inline constexpr std::uint32_t kSectorBytes = 128U * 1024U;
inline constexpr std::uint32_t kKeyr = 0x04;
inline constexpr std::uint32_t kSr = 0x0C;
inline constexpr std::uint32_t kCr = 0x10;
inline constexpr std::uint32_t kKey1 = 0x45670123U;
inline constexpr std::uint32_t kKey2 = 0xCDEF89ABU;
inline constexpr std::uint32_t kSrBusy = 1U << 16U;
inline constexpr std::uint32_t kSrErrors = 0xF2U;  // OPERR, WRPERR, PGAERR, PGPERR, PGSERR
inline constexpr std::uint32_t kSrEop = 1U << 0U;
inline constexpr std::uint32_t kCrPg = 1U << 0U;
inline constexpr std::uint32_t kCrSer = 1U << 1U;
inline constexpr std::uint32_t kCrSnb11 = 11U << 3U;
inline constexpr std::uint32_t kCrPsizeX32 = 2U << 8U;
inline constexpr std::uint32_t kCrStrt = 1U << 16U;
inline constexpr std::uint32_t kCrLock = 1U << 31U;
}  // namespace flash

template <cortex_m::RegisterBlock Interface, cortex_m::RegisterBlock Sector, class KeepAlive>
class FlashStorage {
 public:
  // An erase's polls at most (each a register read and keep_alive: far beyond 2 s on the chip).
  static constexpr std::uint32_t kMaxPolls = 50'000'000;
  static constexpr std::size_t kCapacity = flash::kSectorBytes - 4U;

  FlashStorage(Interface regs, Sector sector, KeepAlive keep_alive)
      : r_(regs), sector_(sector), keep_alive_(keep_alive) {}

  bool write(std::span<const std::byte> in) {
    if (in.size() > kCapacity || !unlock()) {
      return false;
    }
    const bool ok = erase() && program(in);
    r_.write(flash::kCr, flash::kCrLock);
    return ok;
  }

  std::size_t read(std::span<std::byte> out) const {
    const std::uint32_t length = sector_.read(0);
    if (length > kCapacity) {
      return 0;  // erased (0xFFFF_FFFF) or garbage
    }
    const std::size_t n = out.size() < length ? out.size() : length;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t word = sector_.read(static_cast<std::uint32_t>(4U + (k & ~3U)));
      out[k] = static_cast<std::byte>(word >> (8U * (k & 3U)));
    }
    return n;
  }

 private:
  bool unlock() {
    if ((r_.read(flash::kCr) & flash::kCrLock) != 0U) {
      r_.write(flash::kKeyr, flash::kKey1);
      r_.write(flash::kKeyr, flash::kKey2);
    }
    return (r_.read(flash::kCr) & flash::kCrLock) == 0U && idle();
  }

  // Waits for the controller; true when it finished without an error (then cleared).
  bool idle() {
    for (std::uint32_t k = 0; k < kMaxPolls; ++k) {
      const std::uint32_t sr = r_.read(flash::kSr);
      if ((sr & flash::kSrBusy) == 0U) {
        r_.write(flash::kSr, flash::kSrErrors | flash::kSrEop);  // rc_w1
        return (sr & flash::kSrErrors) == 0U;
      }
      keep_alive_();
    }
    return false;
  }

  bool erase() {
    r_.write(flash::kCr, flash::kCrSer | flash::kCrSnb11 | flash::kCrPsizeX32);
    r_.write(flash::kCr, flash::kCrSer | flash::kCrSnb11 | flash::kCrPsizeX32 | flash::kCrStrt);
    return idle();
  }

  bool program(std::span<const std::byte> in) {
    r_.write(flash::kCr, flash::kCrPg | flash::kCrPsizeX32);
    for (std::size_t at = 0; at < in.size(); at += 4) {
      std::uint32_t word = 0xFFFFFFFFU;
      for (std::size_t k = 0; k < 4 && at + k < in.size(); ++k) {
        word &= ~(0xFFU << (8U * k));
        word |= static_cast<std::uint32_t>(in[at + k]) << (8U * k);
      }
      sector_.write(static_cast<std::uint32_t>(4U + at), word);
      if (!idle()) {
        return false;
      }
    }
    sector_.write(0, static_cast<std::uint32_t>(in.size()));  // the length last
    return idle();
  }

  Interface r_;
  Sector sector_;
  KeepAlive keep_alive_;
};

}  // namespace slimo::hal::odrive_v3
