// Progress on stderr for the commands of many items (a sweep's points, a campaign's runs):
// a line every two seconds, none for work shorter than that.
#pragma once

#include <chrono>
#include <cstddef>
#include <iostream>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace slimo::cli {

class ProgressLine {
 public:
  // "slimo COMMAND: 12 of 40 ITEMS (30 %), 4 s"
  ProgressLine(std::string command, std::string items)
      : command_(std::move(command)), items_(std::move(items)) {}

  void operator()(std::size_t done, std::size_t total) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (elapsed >= next_ && done < total) {
      std::cerr << fmt::format(
          "slimo {}: {} of {} {} ({:.0f} %), {:.0f} s\n", command_, done, total, items_,
          100.0 * static_cast<double>(done) / static_cast<double>(total), elapsed);
      next_ = elapsed + 2.0;
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string command_, items_;
  Clock::time_point start_ = Clock::now();
  double next_ = 2.0;
};

}  // namespace slimo::cli
