// The identification experiment a drive runs on its own axis (the IDENTIFYING state): what a
// host downloads before it asks for one, as the parameter set travels (32-bit words, a CRC-32
// over every byte before the crc field), and is validated as a whole against the running
// parameter set before the drive starts.
//
// The excitation is a bounded current reference w_1 = excitation + centring, clamped to the
// set's current limit k_i i_max:
//   steps  a square wave of +-amplitude with the given period (the rigid mechanics: T_m, the
//          friction of each direction and the resistant torque from its accelerations);
//   prbs   a maximum-length pseudo-random binary sequence of +-amplitude, one bit per period
//          (broad-band: the two-mass resonance);
//   chirp  amplitude sin(phase), the frequency swept linearly from f_start to f_end over the
//          duration (the resonance, swept);
// and the centring loop -k_p (theta_M - theta_M0) - k_d n_M holds the axis near its start
// (on the motor side, collocated with the current: on a double integrator, and on the motor
// of an elastic axis, any positive gains are stable), so that an excitation of zero mean does
// not drift out of the travel. The experiment stays inside the window theta_0 +- travel of the
// controlled position (the load's on a two-mass axis) and below the speed limit of motor and
// load: leaving either aborts it to a controlled stop with a fault (IdentificationTravel,
// IdentificationSpeed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "firmware/enum_names.hpp"
#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

inline constexpr std::uint32_t kIdentificationMagic = 0x44494C53U;  // "SLID"
inline constexpr float kMaxIdentificationDuration = 600.0F;         // s

enum class ExcitationKind : std::uint8_t { Steps = 0, Prbs = 1, Chirp = 2 };

struct IdentificationSet {
  std::uint32_t magic;
  ExcitationKind kind;
  std::uint8_t reserved[3];
  float amplitude;    // |w_1| of the excitation (per-unit current reference), <= k_i i_max
  float duration;     // s, (0, kMaxIdentificationDuration]
  float travel;       // the window theta_0 +- travel (per-unit position), inside the travel
  float speed_limit;  // |n| of motor and load during the experiment, (0, max_speed]
  float period;       // s: the square wave's period (steps), a PRBS bit (prbs); >= T_E
  float f_start;      // Hz, chirp: 0 < f_start < f_end <= 1 / (2 T_E)
  float f_end;
  float k_p;          // the centring loop, w_1 per unit of position error, >= 0
  float k_d;          // w_1 per unit of speed, >= 0
  std::uint32_t crc;  // CRC-32 of every byte above
};

static_assert(std::is_trivially_copyable_v<IdentificationSet>);
static_assert(sizeof(IdentificationSet) % 4 == 0, "it travels as 32-bit words");
static_assert(offsetof(IdentificationSet, crc) == sizeof(IdentificationSet) - 4, "no padding");

inline constexpr std::uint8_t kIdentificationWords = sizeof(IdentificationSet) / 4;

// Stable codes of the field a set is refused for (IdentificationStatus.field). Append only.
enum class IdentificationField : std::uint8_t {
  None = 0,
  Magic,
  Crc,
  Kind,
  Amplitude,
  Duration,
  Travel,  // not positive, or the window leaves [travel_min, travel_max] at the start
  SpeedLimit,
  Period,
  Frequencies,
  Centring,
  Reserved,
};

[[nodiscard]] std::uint32_t compute_crc(const IdentificationSet& s);
// Stores the magic and the CRC.
void seal(IdentificationSet& s);

// The first field that makes the set unusable with the running parameters p when the
// experiment starts at theta_0; None when it can run.
[[nodiscard]] IdentificationField validate(const IdentificationSet& s, const ParameterSet& p,
                                           float theta_0);

}  // namespace slimo::firmware

namespace slimo {

template <>
struct EnumNames<firmware::ExcitationKind> {
  static constexpr std::array entries{
      EnumName{firmware::ExcitationKind::Steps, "steps"},
      EnumName{firmware::ExcitationKind::Prbs, "prbs"},
      EnumName{firmware::ExcitationKind::Chirp, "chirp"},
  };
};

template <>
struct EnumNames<firmware::IdentificationField> {
  static constexpr std::array entries{
      EnumName{firmware::IdentificationField::None, "none"},
      EnumName{firmware::IdentificationField::Magic, "magic"},
      EnumName{firmware::IdentificationField::Crc, "crc"},
      EnumName{firmware::IdentificationField::Kind, "kind"},
      EnumName{firmware::IdentificationField::Amplitude, "amplitude"},
      EnumName{firmware::IdentificationField::Duration, "duration"},
      EnumName{firmware::IdentificationField::Travel, "travel"},
      EnumName{firmware::IdentificationField::SpeedLimit, "speed_limit"},
      EnumName{firmware::IdentificationField::Period, "period"},
      EnumName{firmware::IdentificationField::Frequencies, "frequencies"},
      EnumName{firmware::IdentificationField::Centring, "centring"},
      EnumName{firmware::IdentificationField::Reserved, "reserved"},
  };
};

}  // namespace slimo
