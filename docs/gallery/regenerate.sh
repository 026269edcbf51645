#!/bin/sh
# Regenerates the figures of docs/gallery/ (README.md there shows them with these commands) from
# a build's slimo: docs/gallery/regenerate.sh BUILD_DIR. The runs go in a scratch folder; only
# the PNGs are copied here.
set -eu
if [ $# -ne 1 ]; then
  echo "usage: $0 BUILD_DIR (the build whose bin/slimo draws the figures)" >&2
  exit 2
fi
if ! build="$(cd "$1" 2>/dev/null && pwd)"; then
  echo "$0: $1: no such build directory" >&2
  exit 2
fi
slimo="$build/bin/slimo"
if [ ! -x "$slimo" ]; then
  echo "$0: $slimo: not found: give a build directory in which slimo is built (cmake --build)" >&2
  exit 2
fi
if ! command -v gnuplot >/dev/null 2>&1; then
  echo "$0: gnuplot is not on the PATH: slimo draws the figures with it (install gnuplot)" >&2
  exit 2
fi
gallery="$(cd "$(dirname "$0")" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
cd "$scratch"

# figure NAME ARGS...: runs slimo ARGS (which write NAME.png) and keeps NAME.png.
figure() {
  name="$1"
  shift
  "$slimo" "$@" >/dev/null
  cp "$name.png" "$gallery/$name.png"
  echo "docs/gallery/$name.png"
}

figure bench sil --plot bench.png
figure braking-curve sil --speed-limit braking-curve --plot braking-curve.png
figure two-mass sil --plant two-mass --structure two-mass-partial --kw zi:-148 --speed difference \
  --step 0.05 --torque-step 0.3:0.02 --duration 0.6 --plot two-mass.png
figure torque-step sil --torque-step 0.6:0.3 --duration 1 --plot torque-step.png
figure speed sil --structure speed --torque-step 0.1:0.2 --plot speed.png
figure root-locus sweep --plant two-mass --structure two-mass-complete \
  --vary T_L=0.006:0.024:0.0001 --out tl.csv --plot root-locus.png
figure sweep-2d sweep --plant two-mass --structure two-mass-complete \
  --vary T_L=0.006:0.024:0.002 --scale-gain K_mt=0.5:2:0.25 --out tl-kmt.csv --plot sweep-2d.png
