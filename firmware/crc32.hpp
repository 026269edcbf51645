// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320): the check of the parameter set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

namespace slimo::firmware {

[[nodiscard]] std::uint32_t crc32(std::span<const std::byte> data);

// The CRC of a record's bytes before its crc field, which ends it (the parameter set, the
// identification set).
template <typename Record>
[[nodiscard]] std::uint32_t crc32_before_crc(const Record& r) {
  static_assert(std::is_trivially_copyable_v<Record>);
  static_assert(offsetof(Record, crc) == sizeof(Record) - sizeof(r.crc), "crc ends the record");
  std::byte bytes[sizeof(Record)];
  std::memcpy(bytes, &r, sizeof(Record));
  return crc32(std::span<const std::byte>(bytes, offsetof(Record, crc)));
}

}  // namespace slimo::firmware
