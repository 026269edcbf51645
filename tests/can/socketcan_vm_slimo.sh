#!/bin/sh
# slimo itself on a vcan interface (in the test VM's busybox sh, or natively): the interface
# commands' answers on a virtual interface, and a SIL run with controller and plant as two
# processes on the kernel's bus that traces as the in-process run. Prints the socketcan-vm
# lines; exit status 0 iff all pass.
# Usage: socketcan_vm_slimo.sh SLIMO IFACE
slimo=$1
iface=$2
failed=0

expect() {  # DESCRIPTION STATUS PATTERN COMMAND...: COMMAND exits STATUS, its output has PATTERN
  what=$1 want=$2 pattern=$3
  shift 3
  out=$("$@" 2>&1)
  got=$?
  if [ "$got" -eq "$want" ] && printf '%s' "$out" | grep -q -- "$pattern"; then
    echo "socketcan-vm: ok   $what"
  else
    echo "socketcan-vm: FAIL $what (exit $got): $out" | head -n 20
    failed=1
  fi
}

expect "slimo can state $iface" 0 "state: unavailable: .*virtual CAN interface" \
  "$slimo" can state "$iface"
expect "slimo can state $iface --json" 0 '"state": null' "$slimo" can state "$iface" --json
expect "slimo can up $iface --bitrate refused" 2 "can_set_bitrate failed.*virtual" \
  "$slimo" can up "$iface" --bitrate 500000
expect "slimo can down/up $iface" 0 cycled \
  sh -c "'$slimo' can down '$iface' && '$slimo' can up '$iface' && echo cycled"
# Over the kernel's bus the trace is the in-process run's, byte for byte.
expect "slimo sil over socketcan:$iface (controller and plant processes) = inproc" 0 same \
  sh -c "'$slimo' sil --duration 0.05 --trace /tmp/inproc.csv >/dev/null &&
         '$slimo' sil --duration 0.05 --bus socketcan:$iface --trace /tmp/socketcan.csv >/dev/null &&
         cmp /tmp/inproc.csv /tmp/socketcan.csv && echo same"
exit $failed
