# The portable control core: built for the host exactly as for the target, without
# exceptions or RTTI, warnings as errors, and no implicit promotion to double.
add_library(slimo_firmware STATIC
  crc32.cpp
  parameter_set.cpp
  parameter_validation.cpp
  limiter.cpp
  braking_curve.cpp
  control_law.cpp
  measurement.cpp
  speed_observer.cpp
  supervisor.cpp
  identification_set.cpp
  identification_excitation.cpp
  protocol/signal_codec.cpp
  protocol/slcan.cpp)
target_include_directories(slimo_firmware PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(slimo_firmware PRIVATE
  -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Wfloat-conversion -Werror)

# The same interface flags for code that instantiates DriveController<Hal> in firmware
# builds (the host SIL instantiates it with the host HAL, with exceptions allowed there).
add_library(slimo_hal INTERFACE)
target_include_directories(slimo_hal INTERFACE ${PROJECT_SOURCE_DIR})
