// The binary parameter set: what NVM stores, what the CAN layer writes, what the firmware
// runs. One versioned, fixed-size, trivially copyable record with a CRC-32 over every byte
// before the crc field. The host tools produce it from the TOML parameter file
// (parameters/firmware_parameters); the firmware never parses text.
//
// The control law it parameterizes is one generic form for every structure (control_law.hpp):
//   w_top = K_w theta_c + K_R x_R
//   e_n   = w_top - K_theta theta_y            -> speed limiter (k_mn, fixed or segments)
//   e_1   = w_n - K_nM n_M - K_nL n_L - K_mt m_t -> current limiter (k_i i_max)   -> w_1
// theta_y is the controlled position: the motor's (rigid) or the load's (two-mass).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "firmware/enum_names.hpp"
#include "firmware/gains.hpp"
#include "firmware/structures.hpp"

namespace slimo::firmware {

inline constexpr std::uint32_t kParameterMagic = 0x4F4D4C53U;  // "SLMO"
inline constexpr std::uint16_t kParameterVersion = 3;  // 2: the braking curve; 3: current_slew
inline constexpr int kMaxSegments = 8;
inline constexpr int kMaxDifferenceSamples = 8;

enum class SpeedSource : std::uint8_t {
  Difference = 0,  // (theta[k] - theta[k-m]) T_theta / (m T_E) (3.7)
  Observer = 1,    // digital speed observer (3.2.3)
  Sensor = 2,      // a speed sensor of the HAL (tachometer; the SIL's sampled true speed)
};

enum class FaultAction : std::uint8_t {
  Coast = 0,           // inhibit the bridge
  ControlledStop = 1,  // ramp the speed limit to zero, then hold position
};

// None: no speed limiter; Fixed: n_max; Segments: x_lim(e) by segments (2.23, 5.6.8);
// BrakingCurve: n_max, and the ideal braking characteristic of 5.6.4 (firmware/braking_curve.hpp).
enum class SpeedLimitMode : std::uint8_t { None = 0, Fixed = 1, Segments = 2, BrakingCurve = 3 };

// x_lim = c + p |e| for |e| >= e_start (2.23, 2.27).
struct LimitSegment {
  float e_start;
  float c;
  float p;
};

struct ParameterSet {
  std::uint32_t magic;
  std::uint16_t version;
  std::uint16_t size;  // sizeof(ParameterSet)

  StructureId structure;
  SpeedSource speed_source;
  std::uint8_t difference_samples;  // m of (3.7), 1..kMaxDifferenceSamples
  FaultAction fault_action;
  SpeedLimitMode speed_limit_mode;
  std::uint8_t segment_count;
  std::uint8_t reserved[2];

  // Plant and measurement (per-unit, seconds).
  float T_E;      // sampling period
  float T_theta;  // Theta_n / Omega_n (5.15)
  float N_cap;    // encoder counts per nominal displacement (5.16)
  float k_t;      // stiffness for m_t = k_t (theta_M - theta_L) (6.97)
  float T_m;      // inertia time constant of the observer model (5.13)
  float phi;      // per-unit flux (m_e = phi i, 5.11)
  // How fast the analog loop's current follows a step of its reference, per-unit a second:
  // u_max / (r_a T_a), the rise of (5.46) (t_hg = |step| r_a T_a / u_max); 0: at once.
  float current_slew;
  float observer_poles[3];  // s-plane, rad/s

  GainRecord<float> gains;  // the digital controller's (upper case, thesis convention)

  // Limits.
  float i_max;  // |w_1| <= k_i i_max
  float n_max;  // fixed speed limit
  float k_mn;   // w_lim = k_mn x_lim (2.24, 6.81)
  LimitSegment segments[kMaxSegments];
  float braking_current;  // i_b the braking curve plans with (5.93), 0 < i_b <= i_max; else 0

  // Supervisor.
  float travel_min;  // allowed position range of theta_y
  float travel_max;
  float max_speed;        // physical maximum |n|: larger encoder steps are faults
  float command_timeout;  // seconds without a valid set point while RUNNING; 0 = off
  float stop_ramp_time;   // controlled stop: speed limit from n_max to 0 in this time

  std::uint32_t crc;  // CRC-32 of every byte above
};

static_assert(std::is_trivially_copyable_v<ParameterSet>);
static_assert(sizeof(ParameterSet) % 4 == 0);
static_assert(sizeof(GainRecord<float>) == kGainCount * sizeof(float), "the layout of version 3");
static_assert(offsetof(ParameterSet, crc) == sizeof(ParameterSet) - 4, "no padding");

// Computes and stores the CRC (and magic, version, size).
void seal(ParameterSet& p);
[[nodiscard]] std::uint32_t compute_crc(const ParameterSet& p);

}  // namespace slimo::firmware

namespace slimo {

// The names the parameter files and the CLI write and read.
template <>
struct EnumNames<firmware::SpeedSource> {
  static constexpr std::array entries{
      EnumName{firmware::SpeedSource::Difference, "difference"},
      EnumName{firmware::SpeedSource::Observer, "observer"},
      EnumName{firmware::SpeedSource::Sensor, "sensor"},
  };
};

template <>
struct EnumNames<firmware::FaultAction> {
  static constexpr std::array entries{
      EnumName{firmware::FaultAction::Coast, "coast"},
      EnumName{firmware::FaultAction::ControlledStop, "controlled-stop"},
  };
};

template <>
struct EnumNames<firmware::SpeedLimitMode> {
  static constexpr std::array entries{
      EnumName{firmware::SpeedLimitMode::None, "none"},
      EnumName{firmware::SpeedLimitMode::Fixed, "fixed"},
      EnumName{firmware::SpeedLimitMode::Segments, "segments"},
      EnumName{firmware::SpeedLimitMode::BrakingCurve, "braking-curve"},
  };
};

}  // namespace slimo
