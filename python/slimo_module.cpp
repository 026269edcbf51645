// The extension module behind the Python package slimo (python/slimo/__init__.py).
#include "python/bindings.hpp"

PYBIND11_MODULE(_slimo, m) {
  m.doc() = "slimo: hybrid sliding-mode position control (design, SIL, parameter files, CAN logs)";
  slimo::python::add_command_bindings(m);
  slimo::python::add_parameter_bindings(m);
  slimo::python::add_candump_bindings(m);
}
