#!/usr/bin/env bash
# The SocketCAN tests against a real kernel (tests/can/socketcan_vm_check.cpp).
#   socketcan_vm.sh fetch CACHE        Debian's kernel (linux-image-amd64) into CACHE, once
#   socketcan_vm.sh run CACHE CHECK SLIMO
#       CHECK, then slimo itself (socketcan_vm_slimo.sh) on a vcan: natively where this kernel
#       has AF_CAN and vcan, otherwise in a QEMU VM booting that kernel
# Any missing piece (download, module, qemu, boot) is a failure that says which.
set -euo pipefail

mode=$1
cache=$(realpath -m "$2")
kernel_dir=$cache/kernel
modules=(net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko)
boot_timeout=${SLIMO_VM_TIMEOUT:-240}
slimo_checks=$(dirname "$(realpath "$0")")/socketcan_vm_slimo.sh
pass_line='socketcan-vm: all checks passed'

die() {
  echo "socketcan_vm: FAILED: $*" >&2
  exit 1
}

# The package the metapackage points at today (its ABI number changes with security updates).
kernel_package() {
  apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-[0-9]/ {print $2; exit}'
}

fetch() {
  if [ -f "$kernel_dir/.complete" ]; then
    echo "socketcan_vm: kernel cached in $kernel_dir ($(cat "$kernel_dir/.complete"))"
    return
  fi
  local package
  package=$(kernel_package) || true
  [ -n "$package" ] || die "apt-cache knows no linux-image-amd64 dependency (apt-get update?)"
  rm -rf "$kernel_dir" "$cache/download" && mkdir -p "$cache/download"
  (cd "$cache/download" && apt-get download -q "$package") ||
    die "apt-get download $package failed (is Debian's archive reachable?)"
  dpkg-deb -x "$cache"/download/"$package"_*.deb "$kernel_dir" || die "dpkg-deb -x $package"
  rm -rf "$cache/download"
  echo "$package" >"$kernel_dir/.complete"
  echo "socketcan_vm: kernel $package extracted into $kernel_dir"
}

native_possible() {
  modprobe -q -a can can-raw vcan 2>/dev/null || true
  [ -d /proc/net/can ] && ip link add dev slimovcan0 type vcan 2>/dev/null
}

run_native() {
  echo "socketcan_vm: this kernel has AF_CAN and vcan: running natively on slimovcan0"
  trap 'ip link delete slimovcan0' EXIT
  ip link set up slimovcan0
  local status=0
  "$1" slimovcan0 || status=1
  sh "$slimo_checks" "$2" slimovcan0 || status=1
  return $status
}

# /init of the VM: busybox, the CAN modules in dependency order, vcan0, the check, power off.
write_init() {
  cat >"$1" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc && mount -t sysfs sys /sys && mount -t devtmpfs dev /dev
for m in can can-raw can-dev vcan; do
  insmod /modules/$m.ko || echo "socketcan-vm: insmod $m failed"
done
ip link add dev vcan0 type vcan && ip link set up vcan0 || echo "socketcan-vm: no vcan0"
status=0
/socketcan_vm_check vcan0 || status=1
sh /socketcan_vm_slimo.sh /bin/slimo vcan0 || status=1
[ $status -eq 0 ] && echo "socketcan-vm: all checks passed" || echo "socketcan-vm: FAILED"
poweroff -f
INIT
  chmod +x "$1"
}

# SLIMO is linked dynamically: it goes in with the libraries and the loader ldd names.
copy_with_libraries() {  # BINARY ROOT
  cp "$1" "$2/bin/slimo"
  local lib
  for lib in $(ldd "$1" | grep -o '/[^ ]*'); do
    mkdir -p "$2$(dirname "$lib")" && cp -L "$lib" "$2$lib"
  done
}

build_initramfs() {  # CHECK SLIMO ROOT OUT
  local root=$3 version
  [ -f "$kernel_dir/.complete" ] || die "no kernel in $kernel_dir (the socketcan_vm_kernel test fetches it)"
  version=$(basename "$(ls -d "$kernel_dir"/lib/modules/*)")
  [ -x /bin/busybox ] && ! ldd /bin/busybox >/dev/null 2>&1 ||
    die "/bin/busybox is not busybox-static (toolchain/setup.sh installs it)"
  rm -rf "$root" && mkdir -p "$root"/{bin,proc,sys,dev,tmp,modules}
  cp /bin/busybox "$root/bin/busybox"
  for m in "${modules[@]}"; do
    cp "$kernel_dir/lib/modules/$version/kernel/$m" "$root/modules/" || die "module $m missing in $version"
  done
  cp "$1" "$root/socketcan_vm_check"
  copy_with_libraries "$2" "$root"
  cp "$slimo_checks" "$root/socketcan_vm_slimo.sh"
  write_init "$root/init"
  (cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$4" || die "cpio/gzip of the initramfs"
}

run_vm() {
  local work=$cache/run console
  mkdir -p "$work"
  build_initramfs "$1" "$2" "$work/root" "$work/initrd.gz"
  command -v qemu-system-x86_64 >/dev/null || die "no qemu-system-x86_64 (toolchain/setup.sh installs qemu-system-x86)"
  console=$work/console.log
  echo "socketcan_vm: booting $(cat "$kernel_dir/.complete") under qemu (TCG), console in $console"
  local start=$SECONDS
  local status=0
  timeout "$boot_timeout" qemu-system-x86_64 -m 512 -nographic -no-reboot -monitor none \
    -kernel "$kernel_dir"/boot/vmlinuz-* -initrd "$work/initrd.gz" \
    -append "console=ttyS0 panic=-1 quiet" </dev/null >"$console" 2>&1 || status=$?
  grep -ao 'socketcan-vm:.*' "$console" || true
  echo "socketcan_vm: VM boot and test took $((SECONDS - start)) s"
  grep -q "^$pass_line" "$console" && return
  tail -n 30 "$console" >&2
  if [ "$status" -eq 124 ]; then
    die "the VM did not finish within ${boot_timeout} s (see $console)"
  fi
  die "no '$pass_line' on the VM console, qemu exit status $status (see $console)"
}

case $mode in
  fetch) fetch ;;
  run)
    if native_possible; then run_native "$3" "$4"; else run_vm "$3" "$4"; fi
    ;;
  *) die "usage: $0 fetch CACHE | run CACHE CHECK SLIMO" ;;
esac
