#!/usr/bin/env bash
# Installs, from Debian's archive, whatever slimo needs that this machine lacks.
# Idempotent: packages already installed are left alone, apt-get runs only when one is missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev            # linear algebra, matrix exponential (unsupported/MatrixFunctions)
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev      # parameter and scenario files
  nlohmann-json3-dev       # JSON results
  libcli11-dev libfmt-dev  # command line, formatting
  python3 python3-numpy python3-scipy  # the independent peer of the design tests
  libsundials-dev          # CVODE: the independent peer of the SIL (tests/peer/cvode_peer*)
  gnuplot-nox              # plots
  gcovr                    # line coverage of firmware/ (the sanitize preset)
  python3-canmatrix        # an independent DBC decoder for the CAN protocol tests
  libmsgpack-cxx-dev       # the python-can udp_multicast wire format
  clang libclang-rt-14-dev # libFuzzer targets of the frame handling and the log parser
  can-utils python3-can    # the real tools the candump log compatibility tests run
  pybind11-dev python3-pybind11 python3-dev  # the Python module slimo (python/)
  python3-pytest python3-matplotlib  # its tests and the plot of docs/python.md
  python3-serial           # pyserial, for python-can's slcan interface (the SLCAN bus tests)
  libsocketcan-dev         # SocketCAN interface management (slimo can up/down/state)
  qemu-system-x86 busybox-static cpio  # the SocketCAN test VM (tests/can/socketcan_vm.sh)
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib  # Cortex-M4F image
  qemu-system-arm          # the image on an emulated mps2-an386 (slimo pil)
  openocd dfu-util         # flashing the ODrive v3 image (cmake --build --preset odrive-v3 --target flash)
  tmux                     # drives the terminal view of slimo monitor in its tests
  slurmctld slurmd slurm-client slurm-wlm-basic-plugins munge  # a real Slurm for the campaigns' job array test
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} > 0)); then
  echo "toolchain/setup.sh: installing ${missing[*]}"
  as_root=()
  if [ "$(id -u)" -ne 0 ]; then as_root=(sudo); fi
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi
