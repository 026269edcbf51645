// The one error type of the host-side design tools: a clear sentence naming the problem.
#pragma once

#include <stdexcept>
#include <string>

namespace slimo::design {

class DesignError : public std::runtime_error {
 public:
  explicit DesignError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace slimo::design
