// The one table of the control structures of the thesis (5.4, 5.5, 5.7, 6.10, 6.12, 6.14,
// chapter 1): their ids (the firmware's StructureId, the design's Structure), names, the
// gains each feeds back in chain order and the name each gain is shown under (K_n for K_nM
// on a rigid plant, K_thetaL for K_theta on a two-mass plant). Freestanding and constexpr.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/enum_names.hpp"
#include "firmware/gains.hpp"

namespace slimo::firmware {

// Stored in the parameter set: append only.
enum class StructureId : std::uint8_t {
  Speed = 0,                    // speed control, no integrator (5.4)
  Position = 1,                 // position, no integrator (5.5)
  PositionIntegrator = 2,       // position with integrator (5.7)
  TwoMassComplete = 3,          // m_t, n_Mm, n_Lm, theta_L, x_R (6.10)
  TwoMassPartial = 4,           // n_Mm, n_Lm, theta_L, x_R (6.12)
  TwoMassLoad = 5,              // n_Lm, theta_L, x_R (6.14)
  StateFeedback = 6,            // a general state-space plant, every state fed back (chapter 1)
  StateFeedbackIntegrator = 7,  // the same with an integrator on the output (1.6, 4.39)
};

enum class StructurePlant : std::uint8_t { Rigid, TwoMass, StateSpace };

// A gain of a structure and the name it is shown under (reports, files, options).
struct GainLabel {
  Gain gain;
  std::string_view name;
};

// A structure's gains in chain order (k_i, torque, speeds, position, integrator, K_w).
struct GainRow {
  std::size_t count;
  std::array<GainLabel, kGainCount> labels;
  [[nodiscard]] constexpr const GainLabel* begin() const { return labels.data(); }
  [[nodiscard]] constexpr const GainLabel* end() const { return labels.data() + count; }
};

template <typename... Labels>
[[nodiscard]] constexpr GainRow gain_row(Labels... labels) {
  return {sizeof...(labels), {labels...}};
}

struct StructureEntry {
  StructureId id;
  std::string_view name;
  StructurePlant plant;
  bool integrator;
  bool speed_control;  // the reference is a speed (structure `speed`)
  bool firmware_runs;  // the generic control law runs it (not the state-feedback designs)
  // The gains of the record it feeds back; a state-feedback structure also feeds back each
  // plant state with a gain of its own, named by the plant (K_<state>, before these).
  GainRow gains;
};

namespace structure_gains {
inline constexpr GainLabel k_i{Gain::k_i, "k_i"};
inline constexpr GainLabel K_n{Gain::K_nM, "K_n"};
inline constexpr GainLabel K_nM{Gain::K_nM, "K_nM"};
inline constexpr GainLabel K_nL{Gain::K_nL, "K_nL"};
inline constexpr GainLabel K_mt{Gain::K_mt, "K_mt"};
inline constexpr GainLabel K_theta{Gain::K_theta, "K_theta"};
inline constexpr GainLabel K_thetaL{Gain::K_theta, "K_thetaL"};
inline constexpr GainLabel K_R{Gain::K_R, "K_R"};
inline constexpr GainLabel K_w{Gain::K_w, "K_w"};
}  // namespace structure_gains

namespace sg = structure_gains;

// clang-format off
inline constexpr std::array kStructures{
  //             id                                    name                         plant                       integrator speed  firmware
  StructureEntry{StructureId::Speed,                   "speed",                     StructurePlant::Rigid,      false,     true,  true,
                 gain_row(sg::k_i, sg::K_n, sg::K_w)},
  StructureEntry{StructureId::Position,                "position",                  StructurePlant::Rigid,      false,     false, true,
                 gain_row(sg::k_i, sg::K_n, sg::K_theta, sg::K_w)},
  StructureEntry{StructureId::PositionIntegrator,      "position-integrator",       StructurePlant::Rigid,      true,      false, true,
                 gain_row(sg::k_i, sg::K_n, sg::K_theta, sg::K_R, sg::K_w)},
  StructureEntry{StructureId::TwoMassComplete,         "two-mass-complete",         StructurePlant::TwoMass,    true,      false, true,
                 gain_row(sg::k_i, sg::K_mt, sg::K_nM, sg::K_nL, sg::K_thetaL, sg::K_R, sg::K_w)},
  StructureEntry{StructureId::TwoMassPartial,          "two-mass-partial",          StructurePlant::TwoMass,    true,      false, true,
                 gain_row(sg::k_i, sg::K_nM, sg::K_nL, sg::K_thetaL, sg::K_R, sg::K_w)},
  StructureEntry{StructureId::TwoMassLoad,             "two-mass-load",             StructurePlant::TwoMass,    true,      false, true,
                 gain_row(sg::k_i, sg::K_nL, sg::K_thetaL, sg::K_R, sg::K_w)},
  StructureEntry{StructureId::StateFeedback,           "state-feedback",            StructurePlant::StateSpace, false,     false, false,
                 gain_row(sg::K_w)},
  StructureEntry{StructureId::StateFeedbackIntegrator, "state-feedback-integrator", StructurePlant::StateSpace, true,      false, false,
                 gain_row(sg::K_R, sg::K_w)},
};
// clang-format on

// The entry of s; nothing for a value outside the table (a corrupted byte).
[[nodiscard]] constexpr const StructureEntry* find_structure(StructureId s) {
  for (const auto& e : kStructures) {
    if (e.id == s) {
      return &e;
    }
  }
  return nullptr;
}

// The label of gain g in structure s; nothing when s does not feed g back.
[[nodiscard]] constexpr const GainLabel* find_gain(StructureId s, Gain g) {
  const StructureEntry* e = find_structure(s);
  if (e == nullptr) {
    return nullptr;
  }
  for (const GainLabel& label : e->gains) {
    if (label.gain == g) {
      return &label;
    }
  }
  return nullptr;
}

[[nodiscard]] constexpr bool runs_on_firmware(StructureId s) {
  const StructureEntry* e = find_structure(s);
  return e != nullptr && e->firmware_runs;
}
[[nodiscard]] constexpr bool has_integrator(StructureId s) {
  const StructureEntry* e = find_structure(s);
  return e != nullptr && e->integrator;
}
[[nodiscard]] constexpr bool is_two_mass(StructureId s) {
  const StructureEntry* e = find_structure(s);
  return e != nullptr && e->plant == StructurePlant::TwoMass;
}
[[nodiscard]] constexpr bool is_speed_control(StructureId s) {
  const StructureEntry* e = find_structure(s);
  return e != nullptr && e->speed_control;
}

}  // namespace slimo::firmware

namespace slimo {

template <>
struct EnumNames<firmware::StructureId> {
  static constexpr auto entries = [] {
    std::array<EnumName<firmware::StructureId>, firmware::kStructures.size()> out{};
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = {firmware::kStructures[i].id, firmware::kStructures[i].name};
    }
    return out;
  }();
};

}  // namespace slimo
