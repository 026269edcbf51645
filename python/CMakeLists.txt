# The Python package slimo (docs/python.md): the design and SIL commands run in-process, the
# parameter files and the candump decoder, for notebooks. Built unless -DSLIMO_PYTHON=OFF:
# without pybind11 the configuration fails, so that its tests never vanish unnoticed.
option(SLIMO_PYTHON "Build the Python package slimo (pybind11)" ON)
if(NOT SLIMO_PYTHON)
  message(STATUS "python/: not built (-DSLIMO_PYTHON=OFF)")
  return()
endif()
if(SLIMO_SANITIZE)
  # A sanitized module needs the ASan runtime loaded before python3 itself starts.
  message(STATUS "python/: not built under SLIMO_SANITIZE (ASan in a python3 without it)")
  return()
endif()

# Debian's python3, whose packages (python3-numpy, python3-pytest) the package and its tests
# use, as in tests/: not a python3 earlier on PATH (pyenv) that lacks them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "python/: Python 3 or pybind11 not found: run toolchain/setup.sh "
                      "(pybind11-dev, python3-dev), or configure with -DSLIMO_PYTHON=OFF")
endif()

# The package in the build tree (PYTHONPATH=build/python imports it) and its Python, for tests/.
set(SLIMO_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(SLIMO_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
pybind11_add_module(_slimo
  slimo_module.cpp
  command_bindings.cpp
  parameter_bindings.cpp
  candump_bindings.cpp)
set_target_properties(_slimo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/slimo)
target_include_directories(_slimo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_slimo PRIVATE slimo_cli slimo_parameters slimo_can fmt::fmt-header-only
                                     nlohmann_json::nlohmann_json slimo_warnings)
# The pure-Python layer beside the module, copied whenever it changes (a build that does not
# relink the module copies it too, so that an edit shows).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/slimo/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/slimo/__init__.py
          ${CMAKE_CURRENT_BINARY_DIR}/slimo/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slimo/__init__.py
  VERBATIM)
add_custom_target(slimo_python_layer ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/slimo/__init__.py)
add_dependencies(_slimo slimo_python_layer)

# `cmake --install` puts the package in PREFIX/lib/pythonX.Y/site-packages; Debian's own
# python3 looks in dist-packages: give that with -DSLIMO_PYTHON_INSTALL_DIR.
set(SLIMO_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
    CACHE PATH "Where cmake --install puts the Python package slimo (relative: to the prefix)")
install(TARGETS _slimo LIBRARY DESTINATION ${SLIMO_PYTHON_INSTALL_DIR}/slimo)
install(FILES slimo/__init__.py DESTINATION ${SLIMO_PYTHON_INSTALL_DIR}/slimo)
