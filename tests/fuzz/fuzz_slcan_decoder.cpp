// libFuzzer: arbitrary bytes as an SLCAN stream from the UART. The decoder never crashes; fed
// byte by byte or in spans (split where the first input byte says) it yields the same lines;
// every frame it yields is well formed, and written back (with its time stamp, if it had one)
// it reads again as the same frame; its counters add up to the lines it yielded.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <span>

#include "firmware/protocol/slcan.hpp"

namespace {

namespace fw = slimo::firmware::protocol;

bool same(const fw::SlcanLine& a, const fw::SlcanLine& b) {
  return a.kind == b.kind && a.reason == b.reason && a.frame == b.frame &&
         a.has_timestamp == b.has_timestamp && a.timestamp_ms == b.timestamp_ms &&
         a.command == b.command && a.argument == b.argument && a.letter == b.letter;
}

void check_frame(const fw::SlcanLine& line) {
  const fw::CanFrame& f = line.frame;
  if (!fw::well_formed(f) || f.error) {
    std::abort();
  }
  for (std::size_t k = f.remote ? 0 : f.length; k < fw::kMaxDataLength; ++k) {
    if (f.data[k] != 0) {
      std::abort();  // bytes beyond the length (or any, for RTR) are left zero
    }
  }
  std::array<char, fw::kSlcanMaxLine> out{};
  const std::size_t n =
      line.has_timestamp ? fw::encode_slcan(f, line.timestamp_ms, out) : fw::encode_slcan(f, out);
  if (n < 2 || n > fw::kSlcanMaxLine || out[n - 1] != '\r') {
    std::abort();
  }
  const fw::SlcanLine again = fw::parse_slcan_line(std::span<const char>(out.data(), n - 1));
  if (!same(again, line)) {
    std::abort();
  }
}

std::uint32_t total(const fw::SlcanCounters& c) {
  return c.frames + c.commands + c.replies + c.bells + c.rejected_total();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::span<const char> stream(reinterpret_cast<const char*>(bytes), size);
  fw::SlcanDecoder bytewise;
  fw::SlcanDecoder spans;
  const std::size_t chunk = size > 0 ? 1U + static_cast<std::uint8_t>(stream[0]) % 40U : 1U;
  std::size_t lines = 0;
  std::size_t at = 0;  // spans has consumed stream[0, at)
  std::span<const char> pending;
  for (std::size_t k = 0; k < size; ++k) {
    const std::optional<fw::SlcanLine> line = bytewise.feed(stream[k]);
    if (!line) {
      continue;
    }
    ++lines;
    if (line->kind == fw::SlcanKind::Frame) {
      check_frame(*line);
    }
    // The span decoder must yield the same line, ending at the same byte.
    std::optional<fw::SlcanLine> other;
    while (!other) {
      if (pending.empty()) {
        if (at >= size) {
          std::abort();
        }
        pending = stream.subspan(at, std::min(chunk, size - at));
        at += pending.size();
      }
      const std::size_t used = spans.feed(pending, other);
      pending = pending.subspan(used);
    }
    if (!same(*other, *line) || at - pending.size() != k + 1) {
      std::abort();
    }
  }
  if (total(bytewise.counters()) != lines) {
    std::abort();
  }
  return 0;
}
