// libFuzzer: arbitrary text as a candump line. The parser accepts a frame or names the
// reason, never crashes; a frame it accepts is written back and read again unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <variant>

#include "can/candump_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(bytes), size);
  const auto parsed = slimo::can::parse_candump_line(line);
  if (const auto* frame = std::get_if<slimo::can::LoggedFrame>(&parsed)) {
    const std::string again = slimo::can::format_candump_line(*frame);
    const auto reparsed = slimo::can::parse_candump_line(again);
    const auto* same = std::get_if<slimo::can::LoggedFrame>(&reparsed);
    if (same == nullptr || !(*same == *frame)) {
      std::abort();
    }
  }
  return 0;
}
