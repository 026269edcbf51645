#include "firmware/parameter_set.hpp"

#include "firmware/crc32.hpp"

namespace slimo::firmware {

std::uint32_t compute_crc(const ParameterSet& p) {
  return crc32_before_crc(p);
}

void seal(ParameterSet& p) {
  p.magic = kParameterMagic;
  p.version = kParameterVersion;
  p.size = static_cast<std::uint16_t>(sizeof(ParameterSet));
  p.crc = compute_crc(p);
}

}  // namespace slimo::firmware
