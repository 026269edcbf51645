// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320): the check of the parameter set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace slimo::firmware {

[[nodiscard]] std::uint32_t crc32(std::span<const std::byte> data);

}  // namespace slimo::firmware
