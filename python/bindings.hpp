// The parts of the module _slimo, one per concept; slimo_module.cpp adds them all.
#pragma once

#include <pybind11/pybind11.h>

namespace slimo::python {

// run_command: a CLI command (design, sil) in this process, its output and its trace.
void add_command_bindings(pybind11::module_& m);
// ParameterSet, read_parameter_file, write_parameter_file.
void add_parameter_bindings(pybind11::module_& m);
// read_candump: a candump log decoded to physical values.
void add_candump_bindings(pybind11::module_& m);

}  // namespace slimo::python
