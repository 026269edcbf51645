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

}  // namespace slimo::firmware
