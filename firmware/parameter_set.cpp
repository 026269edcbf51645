#include "firmware/parameter_set.hpp"

#include <cstddef>
#include <cstring>
#include <span>

#include "firmware/crc32.hpp"

namespace slimo::firmware {

std::uint32_t compute_crc(const ParameterSet& p) {
  std::byte bytes[sizeof(ParameterSet)];
  std::memcpy(bytes, &p, sizeof(ParameterSet));
  return crc32(std::span<const std::byte>(bytes, offsetof(ParameterSet, crc)));
}

void seal(ParameterSet& p) {
  p.magic = kParameterMagic;
  p.version = kParameterVersion;
  p.size = static_cast<std::uint16_t>(sizeof(ParameterSet));
  p.crc = compute_crc(p);
}

bool has_integrator(StructureId s) {
  return s != StructureId::Speed && s != StructureId::Position;
}

bool is_two_mass(StructureId s) {
  return s == StructureId::TwoMassComplete || s == StructureId::TwoMassPartial ||
         s == StructureId::TwoMassLoad;
}

bool is_speed_control(StructureId s) {
  return s == StructureId::Speed;
}

}  // namespace slimo::firmware
