// The DRV8301 gate driver of each ODrive v3 axis (TI SLOS719): three half-bridge gate drivers,
// the two shunt amplifiers and the power stage's protection, set up and read over SPI. A frame
// is 16 bits, mode 1: bit 15 read (1) or write (0), bits 14..11 the address, bits 10..0 the
// data; the answer to a frame comes in the next one (bit 15 then the frame fault). The drive
// uses: Control 1 (0x2) the gate current, the PWM mode (six inputs: TIM1's complementary
// outputs), the over-current mode and its V_DS threshold; Control 2 (0x3) the shunt amplifiers'
// gain; Status 1 and 2 (0x0, 0x1) what tripped. The nFAULT pin is the trip itself (the
// FaultInputs of the drive); the status says which.
//
// A template over the SPI transfer (one 16-bit frame out, one in, the chip select around it).
#pragma once

#include <concepts>
#include <cstdint>
#include <optional>

namespace slimo::hal::odrive_v3 {

namespace drv8301 {
inline constexpr std::uint16_t kStatus1 = 0x0;
inline constexpr std::uint16_t kStatus2 = 0x1;
inline constexpr std::uint16_t kControl1 = 0x2;
inline constexpr std::uint16_t kControl2 = 0x3;
inline constexpr std::uint16_t kRead = 1U << 15U;
inline constexpr std::uint16_t kFrameFault = 1U << 15U;  // in an answer
inline constexpr std::uint16_t kDataMask = 0x7FF;
inline constexpr std::uint16_t kStatus1Fault = 1U << 10U;
inline constexpr std::uint16_t kStatus1GvddUnder = 1U << 9U;
inline constexpr std::uint16_t kStatus1PvddUnder = 1U << 8U;
inline constexpr std::uint16_t kStatus1OverTemperature = 1U << 7U;  // shut down
inline constexpr std::uint16_t kStatus1OverCurrents = 0x3F;         // FETxx_OC, bits 5..0
inline constexpr std::uint16_t kControl1GateReset = 1U << 2U;       // clears latched faults
}  // namespace drv8301

enum class ShuntGain : std::uint16_t { G10 = 0, G20 = 1, G40 = 2, G80 = 3 };  // V/V

struct Drv8301Settings {
  std::uint16_t gate_current = 0;  // 0: 1.7 A peak
  std::uint16_t ocp_mode = 1;      // 1: over-current latches the gates off
  std::uint16_t oc_adj = 15;       // V_DS threshold code (0.358 V at 15: datasheet table 13)
  ShuntGain gain = ShuntGain::G40;
  [[nodiscard]] constexpr std::uint16_t control1() const {
    return static_cast<std::uint16_t>((gate_current & 3U) | ((ocp_mode & 3U) << 4U) |
                                      ((oc_adj & 0x1FU) << 6U));  // PWM_MODE 0: six inputs
  }
  [[nodiscard]] constexpr std::uint16_t control2() const {
    return static_cast<std::uint16_t>(static_cast<std::uint16_t>(gain) << 2U);
  }
};

struct Drv8301Status {
  bool answered = false;  // the two status frames came back without a frame fault
  bool fault = false, gvdd_under = false, pvdd_under = false, over_temperature = false;
  std::uint16_t over_currents = 0;  // FETHA .. FETLC, bit 5 .. 0
  std::uint16_t device_id = 0;
};

template <class Spi>
concept SpiFrames = requires(Spi& s, std::uint16_t out) {
  { s.transfer(out) } -> std::same_as<std::uint16_t>;
};

template <SpiFrames Spi>
class Drv8301 {
 public:
  explicit Drv8301(Spi spi) : spi_(spi) {}

  // Writes both control registers and reads them back: false when the chip does not hold
  // them (not powered, not wired, another chip).
  bool configure(const Drv8301Settings& s) {
    write(drv8301::kControl1, s.control1());
    write(drv8301::kControl2, s.control2());
    const auto c1 = read(drv8301::kControl1);
    const auto c2 = read(drv8301::kControl2);
    return c1 && c2 && *c1 == s.control1() && *c2 == s.control2();
  }

  [[nodiscard]] Drv8301Status status() {
    Drv8301Status st;
    const auto s1 = read(drv8301::kStatus1);
    const auto s2 = read(drv8301::kStatus2);
    if (!s1 || !s2) {
      return st;
    }
    st.answered = true;
    st.fault = (*s1 & drv8301::kStatus1Fault) != 0U;
    st.gvdd_under = (*s1 & drv8301::kStatus1GvddUnder) != 0U;
    st.pvdd_under = (*s1 & drv8301::kStatus1PvddUnder) != 0U;
    st.over_temperature = (*s1 & drv8301::kStatus1OverTemperature) != 0U;
    st.over_currents = *s1 & drv8301::kStatus1OverCurrents;
    st.device_id = *s2 & 0xFU;
    return st;
  }

  // Clears the latched faults (Control 1's GATE_RESET, which the chip clears itself).
  void reset_faults(const Drv8301Settings& s) {
    write(drv8301::kControl1, s.control1() | drv8301::kControl1GateReset);
  }

 private:
  static constexpr std::uint16_t frame(std::uint16_t address, std::uint16_t data) {
    return static_cast<std::uint16_t>((address << 11U) | (data & drv8301::kDataMask));
  }
  void write(std::uint16_t address, std::uint16_t data) {
    (void)spi_.transfer(frame(address, data));
  }
  // A register's value: the read frame, then any frame to clock the answer out.
  std::optional<std::uint16_t> read(std::uint16_t address) {
    (void)spi_.transfer(drv8301::kRead | frame(address, 0));
    const std::uint16_t answer = spi_.transfer(drv8301::kRead | frame(address, 0));
    if ((answer & drv8301::kFrameFault) != 0U || ((answer >> 11U) & 0xFU) != address) {
      return std::nullopt;
    }
    return static_cast<std::uint16_t>(answer & drv8301::kDataMask);
  }

  Spi spi_;
};

}  // namespace slimo::hal::odrive_v3
