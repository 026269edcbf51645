// A candump log (`slimo sil --candump`, candump -l) decoded by the built-in definitions into
// NumPy arrays of physical values, one dict per message: what `slimo decode` prints, as data.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl/filesystem.h>

#include "can/log_decoder.hpp"
#include "firmware/protocol/protocol_definition.hpp"
#include "python/bindings.hpp"

namespace py = pybind11;

namespace slimo::python {

namespace {

using Columns = std::map<std::string, std::vector<double>>;  // time_s and each signal

// Each decoded message's frames, column by column; the unknown frames are only counted.
std::map<std::string, Columns> messages_of(const can::DecodedLog& log) {
  std::map<std::string, Columns> messages;
  for (const can::DecodedLogFrame& f : log.frames) {
    if (f.decoding.message == nullptr) {
      continue;
    }
    Columns& columns = messages[f.decoding.message->name];
    columns["time_s"].push_back(static_cast<double>(f.logged.time_us) * 1e-6);
    for (const can::DecodedSignal& s : f.decoding.signals) {
      columns[s.definition->name].push_back(s.value);
    }
  }
  return messages;
}

py::dict to_python(const std::map<std::string, Columns>& messages) {
  py::dict out;
  for (const auto& [message, columns] : messages) {
    py::dict arrays;
    for (const auto& [name, v] : columns) {
      arrays[py::str(name)] = py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
    }
    out[py::str(message)] = arrays;
  }
  return out;
}

}  // namespace

void add_candump_bindings(py::module_& m) {
  m.def(
      "decode_candump",
      [](const std::filesystem::path& path, int node) {
        const int max_node = firmware::protocol::kMaxNodeId;
        if (node < 1 || node > max_node) {
          throw py::value_error(fmt::format("node {}: a node id is 1..{}", node, max_node));
        }
        can::DecodedLog log;
        try {
          log = can::decode_log_file(path, can::builtin_decoder(static_cast<std::uint8_t>(node)));
        } catch (const std::exception& e) {
          throw py::value_error(e.what());
        }
        return py::make_tuple(to_python(messages_of(log)), log.unknown, log.rejected.total());
      },
      py::arg("path"), py::arg("node") = 1,
      "Decodes a candump log: ({message: {time_s, signal: array}}, unknown frames, rejected "
      "lines).");
}

}  // namespace slimo::python
