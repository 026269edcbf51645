// The ODrive v3 port's parameter storage in flash (hal/odrive_v3/flash_storage.hpp) against the
// register-level model of the flash interface (flash_model.hpp): a set written reads back
// byte for byte and the interface is locked again, a second write replaces the first (erase,
// then program), an erased sector reads as no set, the watchdog is kept alive through the
// erase, and a failure is reported, never a half-written set read as valid.
#include <array>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include <cstring>

#include "firmware/parameter_validation.hpp"
#include "hal/drive_hal.hpp"
#include "hal/odrive_v3/flash_storage.hpp"
#include "tests/hal/flash_model.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo {
namespace {

struct KeepAlive {
  int* count;
  void operator()() const { ++*count; }
};
using Storage =
    hal::odrive_v3::FlashStorage<testing::FlashRegisters, testing::FlashSector, KeepAlive>;
static_assert(hal::ParameterStorage<Storage>);

struct Flash {
  testing::FlashModel model;
  int alive = 0;
  Storage storage{testing::FlashRegisters{&model}, testing::FlashSector{&model}, KeepAlive{&alive}};
};

std::vector<std::byte> blob(std::size_t n, int seed) {
  std::vector<std::byte> b(n);
  for (std::size_t k = 0; k < n; ++k) {
    b[k] = static_cast<std::byte>((k * 7U + static_cast<std::size_t>(seed)) & 0xFFU);
  }
  return b;
}

TEST(FlashStorage, ASetWrittenReadsBackWholeAndTheInterfaceIsLockedAgain) {
  Flash f;
  std::array<std::byte, 256> out{};
  EXPECT_EQ(f.storage.read(out), 0U);  // erased: no set
  const auto in = blob(sizeof(firmware::ParameterSet), 1);
  ASSERT_TRUE(f.storage.write(in));
  EXPECT_TRUE(f.model.locked());
  std::vector<std::byte> back(in.size());
  ASSERT_EQ(f.storage.read(back), in.size());
  EXPECT_EQ(back, in);
  EXPECT_GT(f.alive, 900);  // the watchdog reloaded through the erase's polls
}

TEST(FlashStorage, ASecondWriteReplacesTheFirst) {
  Flash f;
  ASSERT_TRUE(f.storage.write(blob(301, 2)));  // not a whole number of words
  const auto second = blob(97, 3);
  ASSERT_TRUE(f.storage.write(second));
  EXPECT_EQ(f.model.erases, 2);
  std::vector<std::byte> back(400);
  ASSERT_EQ(f.storage.read(back), second.size());
  back.resize(second.size());
  EXPECT_EQ(back, second);
}

TEST(FlashStorage, AFailedProgrammingIsReportedAndLeavesNoSet) {
  Flash f;
  f.model.fail_at_word = 3;  // a reset, or a worn cell, in the middle of the blob
  EXPECT_FALSE(f.storage.write(blob(64, 4)));
  EXPECT_TRUE(f.model.locked());
  std::array<std::byte, 64> out{};
  EXPECT_EQ(f.storage.read(out), 0U);  // the length word is written last: still erased
  Flash huge;
  EXPECT_FALSE(huge.storage.write(std::vector<std::byte>(Storage::kCapacity + 1)));
}

TEST(FlashStorage, TheDrivesOwnSetComesBackValid) {
  Flash f;
  const auto set = testing::firmware_set(testing::bench_spec());
  std::vector<std::byte> bytes(sizeof(set));
  std::memcpy(bytes.data(), &set, sizeof(set));
  ASSERT_TRUE(f.storage.write(bytes));
  std::vector<std::byte> back(sizeof(firmware::ParameterSet));
  ASSERT_EQ(f.storage.read(back), sizeof(firmware::ParameterSet));
  EXPECT_EQ(back, bytes);
  firmware::ParameterSet loaded{};
  std::memcpy(&loaded, back.data(), sizeof(loaded));
  EXPECT_EQ(firmware::validate(loaded).error, firmware::ParameterError::None);
}

}  // namespace
}  // namespace slimo
