# Cross build for a Cortex-M4F (ARMv7E-M, single-precision FPU) with Debian's
# gcc-arm-none-eabi and newlib-nano. Used by `cmake --preset cortex-m4f`.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the image formats")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the size report")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "nm for the link checks")
# The compiler checks link a program: a static library needs no startup code or linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# -ffp-contract=off: no fused multiply-add where the source has a multiply and an add, so the
# float32 arithmetic rounds as on the host (x86-64 without FMA) and a PIL run reproduces the
# SIL to the bit.
set(SLIMO_TARGET_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffp-contract=off")
set(CMAKE_C_FLAGS_INIT "${SLIMO_TARGET_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${SLIMO_TARGET_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti \
-fno-unwind-tables -fno-asynchronous-unwind-tables -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${SLIMO_TARGET_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${SLIMO_TARGET_FLAGS} -Wl,--gc-sections --specs=nano.specs")
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2")
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
