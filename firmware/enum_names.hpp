// One name <-> value table per enum, and the lookups over it: the single place an enum's
// printed names live (no switch pairs). Freestanding and constexpr, so the firmware uses the
// same tables as the host tools; nothing here allocates.
//
// Give an enum its names by specialising EnumNames beside it:
//   template <> struct EnumNames<DriveState> {
//     static constexpr std::array entries{EnumName{DriveState::Disabled, "DISABLED"}, ...};
//   };
// then name_of(v), parse_name<E>(text) and names_of<E>() (for an error that lists the valid
// names: fmt::join(names_of<E>(), ", ")).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace slimo {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};
// For compilers without class template argument deduction for aggregates (the fuzzers'
// clang): EnumName{DriveState::Ready, "READY"} is an EnumName<DriveState>.
template <typename E>
EnumName(E, std::string_view) -> EnumName<E>;

// Specialise with `static constexpr std::array entries` of EnumName<E>, in value order.
template <typename E>
struct EnumNames;

// The name of v; empty for a value outside the table (a corrupted byte, say).
template <typename E>
[[nodiscard]] constexpr std::string_view name_of(E v) {
  for (const auto& e : EnumNames<E>::entries) {
    if (e.value == v) {
      return e.name;
    }
  }
  return {};
}

// The value named `name` exactly; nothing for any other text.
template <typename E>
[[nodiscard]] constexpr std::optional<E> parse_name(std::string_view name) {
  for (const auto& e : EnumNames<E>::entries) {
    if (e.name == name) {
      return e.value;
    }
  }
  return std::nullopt;
}

// Every name, in table order.
template <typename E>
[[nodiscard]] constexpr auto names_of() {
  constexpr auto& entries = EnumNames<E>::entries;
  std::array<std::string_view, entries.size()> names{};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    names[i] = entries[i].name;
  }
  return names;
}

}  // namespace slimo
