// The gains of the digital controller, one typed record for the design (double), the
// parameter files and the firmware's parameter set (float): thesis convention, upper case
// for the digital gains, k_i the analog current feedback (1.38).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/enum_names.hpp"

namespace slimo::firmware {

// Every gain the generic control law (control_law.hpp) runs, in the record's field order.
enum class Gain : std::uint8_t { k_i, K_theta, K_nM, K_nL, K_mt, K_R, K_w };
inline constexpr std::size_t kGainCount = 7;

template <typename T>
struct GainRecord {
  T k_i;      // analog current feedback coefficient (1.38)
  T K_theta;  // controlled position: theta (rigid) or theta_L (two-mass)
  T K_nM;     // motor speed (n on a rigid plant)
  T K_nL;     // load speed
  T K_mt;     // shaft torque m_t (two-mass complete, 6.10)
  T K_R;      // integrator x_R (4.39)
  T K_w;      // reference (4.46)

  [[nodiscard]] constexpr T& operator[](Gain g) { return this->*kMembers[index(g)]; }
  [[nodiscard]] constexpr const T& operator[](Gain g) const { return this->*kMembers[index(g)]; }

 private:
  [[nodiscard]] static constexpr std::size_t index(Gain g) { return static_cast<std::size_t>(g); }
  static constexpr std::array<T GainRecord::*, kGainCount> kMembers{
      &GainRecord::k_i,  &GainRecord::K_theta, &GainRecord::K_nM, &GainRecord::K_nL,
      &GainRecord::K_mt, &GainRecord::K_R,     &GainRecord::K_w};
};

}  // namespace slimo::firmware

namespace slimo {

// The record's own names; a structure shows some under other names (structures.hpp).
template <>
struct EnumNames<firmware::Gain> {
  static constexpr std::array entries{
      EnumName{firmware::Gain::k_i, "k_i"},   EnumName{firmware::Gain::K_theta, "K_theta"},
      EnumName{firmware::Gain::K_nM, "K_nM"}, EnumName{firmware::Gain::K_nL, "K_nL"},
      EnumName{firmware::Gain::K_mt, "K_mt"}, EnumName{firmware::Gain::K_R, "K_R"},
      EnumName{firmware::Gain::K_w, "K_w"},
  };
};

}  // namespace slimo
