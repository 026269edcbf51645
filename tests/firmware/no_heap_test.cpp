// The control step allocates nothing: every allocation path (operator new, malloc, calloc,
// realloc) is counted while the firmware steps, for the bench and a two-mass structure.
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "firmware/drive_controller.hpp"
#include "hal/host/host_hal.hpp"
#include "tests/support/firmware_sets.hpp"

namespace {
bool counting = false;
long allocations = 0;
}  // namespace

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  allocations += counting ? 1 : 0;
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  allocations += counting ? 1 : 0;
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  allocations += counting ? 1 : 0;
  return __real_realloc(p, size);
}
}

void* operator new(std::size_t size) {
  allocations += counting ? 1 : 0;
  void* p = __real_malloc(size);  // counted once, not again by __wrap_malloc
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace slimo::firmware {
namespace {

using hal::host::HostHal;

void expect_no_allocation(const ParameterSet& p) {
  HostHal hal;
  DriveController<HostHal> drive(hal);
  ASSERT_EQ(drive.load_parameters(p).status, CommandStatus::Accepted);
  ASSERT_EQ(drive.enable(), CommandStatus::Accepted);
  ASSERT_EQ(drive.set_setpoint(0.5F), CommandStatus::Accepted);
  allocations = 0;
  counting = true;
  for (int k = 0; k < 2000; ++k) {
    hal.motor.counts += static_cast<std::uint32_t>(k % 3);  // the axis moves
    hal.load.counts += static_cast<std::uint32_t>(k % 2);
    drive.step();
    (void)drive.set_setpoint(0.5F);
  }
  counting = false;
  EXPECT_EQ(allocations, 0);
}

TEST(NoHeap, CountingWorks) {
  counting = true;
  allocations = 0;
  void* volatile p = std::malloc(16);
  int* volatile q = new int(3);
  counting = false;
  std::free(p);
  delete q;
  EXPECT_EQ(allocations, 2);
}

TEST(NoHeap, ControlStepOfPositionIntegrator) {
  testing::FirmwareSetSpec s = testing::bench_spec();
  s.speed_limit = design::SpeedLimitMode::Segments;
  s.speed_source = SpeedSource::Observer;
  expect_no_allocation(testing::firmware_set(s));
}

TEST(NoHeap, ControlStepOfTwoMassPartial) {
  expect_no_allocation(testing::firmware_set(testing::two_mass_partial_spec()));
}

}  // namespace
}  // namespace slimo::firmware
