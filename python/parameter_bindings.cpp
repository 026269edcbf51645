// The parameter set of the firmware (parameters/parameter_file.hpp) as the Python class
// ParameterSet: read, inspected, its gains changed and written, checked as `slimo sil --params`
// checks it.
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "design/controller_structure.hpp"
#include "parameters/parameter_file.hpp"
#include "python/bindings.hpp"

namespace py = pybind11;

namespace slimo::python {

namespace {

using parameters::ParameterFile;

// The gains of the set's structure by name ("K_n": 39.91), in the order names() lists them.
std::map<std::string, double> gains_of(const ParameterFile& p) {
  std::map<std::string, double> gains;
  const std::string names = p.gains.names();
  for (std::size_t begin = 0; begin < names.size();) {
    const std::size_t end = std::min(names.find(", ", begin), names.size());
    const std::string name = names.substr(begin, end - begin);
    gains[name] = *p.gains.find(name);
    begin = end + 2;
  }
  return gains;
}

void set_gains(ParameterFile& p, const std::map<std::string, double>& gains) {
  for (const auto& [name, value] : gains) {
    double* gain = p.gains.find(name);
    if (gain == nullptr) {
      throw py::value_error(
          fmt::format("{} is not a gain of this structure; use one of {}", name, p.gains.names()));
    }
    *gain = value;
  }
}

// The library's refusals (a file's line and key, a write that failed) as ValueError.
template <typename Body>
auto refused_as_value_error(const Body& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

void add_parameter_bindings(py::module_& m) {
  py::class_<ParameterFile>(m, "ParameterSet",
                            "The firmware's parameter set: what `slimo design --params-out` "
                            "writes and `slimo sil --params` runs.")
      .def_property_readonly("plant", [](const ParameterFile& p) { return p.plant.preset; })
      .def_property_readonly(
          "structure",
          [](const ParameterFile& p) { return std::string(design::info(p.structure).name); })
      .def_readwrite("te", &ParameterFile::T_E, "the sampling period T_E [s]")
      .def_readwrite("k_mn", &ParameterFile::k_mn,
                     "the speed limiter's coefficient: the speed gains' sum")
      .def_property("gains", &gains_of, &set_gains,
                    "the structure's gains by name; assign a dict to change some of them")
      .def("to_toml", &parameters::to_toml, "the set as its file's text")
      .def("__repr__", [](const ParameterFile& p) {
        return fmt::format("<slimo.ParameterSet {} {}, T_E = {} s>", p.plant.preset,
                           design::info(p.structure).name, p.T_E);
      });
  m.def(
      "read_parameter_file",
      [](const std::filesystem::path& path) {
        return refused_as_value_error([&] { return parameters::read_parameter_file(path); });
      },
      py::arg("path"), "Reads and checks a parameter file (TOML); ValueError names the problem.");
  m.def(
      "write_parameter_file",
      [](const std::filesystem::path& path, const ParameterFile& set) {
        refused_as_value_error([&] { parameters::write_parameter_file(path, set); });
      },
      py::arg("path"), py::arg("set"), "Writes the set to a parameter file (TOML).");
}

}  // namespace slimo::python
