// A register-level model of the STM32F405's flash interface and one 128 KiB sector (RM0090
// chapter 3): the lock (CR.LOCK, opened by KEY1 then KEY2; a wrong sequence locks it until
// reset), sector erase (SER, SNB, STRT: the sector to 0xFF, busy for `erase_polls` reads of
// SR), word programming (PG with PSIZE x32: a word written to the sector clears bits only,
// busy for a read; writing the sector without PG, or while locked, sets PGSERR and changes
// nothing), the status flags cleared by writing 1, and a programming failure injected at a
// given word. Not modelled: the
// other sectors, mass erase, the option bytes, read protection, the other parallelisms.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "hal/odrive_v3/flash_storage.hpp"

namespace slimo::testing {

class FlashModel {
 public:
  FlashModel() : sector_(hal::odrive_v3::flash::kSectorBytes / 4, 0xFFFFFFFFU) {}

  // The interface's registers.
  std::uint32_t read_register(std::uint32_t offset) {
    namespace f = hal::odrive_v3::flash;
    if (offset == f::kCr) {
      return cr_ | (locked_ ? f::kCrLock : 0U);
    }
    if (offset == f::kSr) {
      if (busy_reads_ > 0) {
        --busy_reads_;
        return sr_ | f::kSrBusy;
      }
      return sr_;
    }
    throw std::out_of_range("flash model: read of an unmodelled register");
  }
  void write_register(std::uint32_t offset, std::uint32_t v) {
    namespace f = hal::odrive_v3::flash;
    if (offset == f::kKeyr) {
      const bool expected = (keys_ == 0 && v == f::kKey1) || (keys_ == 1 && v == f::kKey2);
      keys_ = expected ? keys_ + 1 : 2;  // a wrong key: locked until reset
      locked_ = !(expected && keys_ == 2) && locked_;
      if (!expected) {
        bricked_ = true;
      }
      return;
    }
    if (offset == f::kSr) {
      sr_ &= ~v;
      return;
    }
    if (offset != f::kCr) {
      throw std::out_of_range("flash model: write of an unmodelled register");
    }
    if ((v & f::kCrLock) != 0U) {
      locked_ = true;
      keys_ = bricked_ ? 2 : 0;
    }
    if (locked_) {
      return;
    }
    cr_ = v & ~f::kCrLock & ~f::kCrStrt;
    const bool erase_11 = (v & f::kCrSer) != 0U && ((v >> 3U) & 0xFU) == 11U;
    if ((v & f::kCrStrt) != 0U && erase_11) {
      std::fill(sector_.begin(), sector_.end(), 0xFFFFFFFFU);
      busy_reads_ = erase_polls;
      sr_ |= f::kSrEop;
      ++erases;
    }
  }

  // The sector's memory.
  std::uint32_t read_word(std::uint32_t offset) const { return sector_.at(offset / 4); }
  void write_word(std::uint32_t offset, std::uint32_t v) {
    namespace f = hal::odrive_v3::flash;
    const bool programming =
        !locked_ && (cr_ & f::kCrPg) != 0U && ((cr_ >> 8U) & 3U) == 2U && offset % 4 == 0;
    if (!programming || programmed_ == fail_at_word) {
      sr_ |= 1U << 7U;  // PGSERR
      return;
    }
    ++programmed_;
    sector_.at(offset / 4) &= v;  // programming clears bits only
    busy_reads_ = 1;
    sr_ |= f::kSrEop;
  }

  std::uint32_t erase_polls = 1000;
  int fail_at_word = -1;  // the word programming fails at (a worn cell), counted from 0
  int erases = 0;
  [[nodiscard]] bool locked() const { return locked_; }

 private:
  std::vector<std::uint32_t> sector_;
  std::uint32_t cr_ = 0, sr_ = 0;
  bool locked_ = true, bricked_ = false;
  int keys_ = 0;
  std::uint32_t busy_reads_ = 0;
  int programmed_ = 0;
};

struct FlashRegisters {
  FlashModel* model;
  std::uint32_t read(std::uint32_t offset) const { return model->read_register(offset); }
  void write(std::uint32_t offset, std::uint32_t v) const { model->write_register(offset, v); }
};

struct FlashSector {
  FlashModel* model;
  std::uint32_t read(std::uint32_t offset) const { return model->read_word(offset); }
  void write(std::uint32_t offset, std::uint32_t v) const { model->write_word(offset, v); }
};

}  // namespace slimo::testing
