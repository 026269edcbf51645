// A driver's register access (hal/cortex_m/register_block.hpp) to a register-level model it
// does not own: the model's read and write, by pointer, as a driver copies its block.
#pragma once

#include <cstdint>

namespace slimo::testing {

template <class Model>
struct ModelRegisters {
  Model* model;
  std::uint32_t read(std::uint32_t offset) const { return model->read(offset); }
  void write(std::uint32_t offset, std::uint32_t v) const { model->write(offset, v); }
};

}  // namespace slimo::testing
