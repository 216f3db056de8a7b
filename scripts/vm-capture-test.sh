#!/usr/bin/env bash
# Tests the capture backends against the kernel's own virtual drivers: boots Debian's kernel under
# qemu-system-x86_64 (software emulation, no KVM, no network) with a small initramfs holding
# busybox, the media modules and moccd-capture-check, which captures from three vivid devices
# through the V4L2 backend (single-planar, then multi-planar) and prints one result line each.
# The host reads the lines from the serial console and fails on a missing or failed result.
#
# Usage: scripts/vm-capture-test.sh [path/to/moccd-capture-check]
#   MOCCD_VM_TEST=skip   skips the test (said so on the output, exit 0)
# Needs root for apt-get (sudo otherwise). Downloads and builds are cached under build/vm.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
work="$root/build/vm"
checker="${1:-$root/build/host/src/tools/moccd-capture-check/moccd-capture-check}"
started=$(date +%s)

say() { echo "vm-capture-test: $*"; }
fail() { say "FAILED: $*"; exit 1; }
if [ "${MOCCD_VM_TEST:-}" = "skip" ]; then say "SKIPPED (MOCCD_VM_TEST=skip)"; exit 0; fi
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive

# The running kernel package of Debian 12: security updates move it, so ask the metapackage.
kernel_version() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    sed -n 's/^ *Depends: linux-image-\([0-9][^ ]*-amd64\)$/\1/p' | head -n 1
}
kver=$(kernel_version)
if [ -z "$kver" ]; then
  $SUDO apt-get update -qq || true
  kver=$(kernel_version)
fi
[ -n "$kver" ] || fail "apt-cache cannot resolve linux-image-amd64 to a kernel version"
say "kernel $kver"

# Host tools: qemu and a static busybox for the initramfs.
need=()
for p in qemu-system-x86 busybox-static; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  say "installing ${need[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" > /dev/null ||
    fail "cannot install ${need[*]} from the apt archive"
fi

# The kernel image package, unpacked (not installed: no bootloader or initramfs hooks run).
kdir="$work/kernel-$kver"
if [ ! -f "$kdir/.unpacked" ]; then
  say "fetching linux-image-$kver"
  rm -rf "$kdir" && mkdir -p "$kdir/debs" && chmod 777 "$kdir/debs"
  (cd "$kdir/debs" && apt-get download "linux-image-$kver" > /dev/null 2>&1) ||
    fail "cannot download linux-image-$kver from the apt archive"
  dpkg-deb -x "$kdir"/debs/linux-image-*.deb "$kdir/root"
  rm -rf "$kdir/debs"
  touch "$kdir/.unpacked"
fi
vmlinuz="$kdir/root/boot/vmlinuz-$kver"
moddir="$kdir/root/lib/modules/$kver"
[ -f "$vmlinuz" ] || fail "no $vmlinuz in the package"

if [ ! -x "$checker" ]; then
  say "building moccd-capture-check"
  cmake --preset host > /dev/null
  cmake --build --preset host --target moccd-capture-check > /dev/null
fi
[ -x "$checker" ] || fail "no checker binary at $checker"

# Modules in load order: the package has no modules.dep, so follow each module's depends= field.
declare -A module_path=() loaded=()
order=()
while IFS= read -r path; do
  name=$(basename "$path" .ko)
  module_path[${name//-/_}]=$path
done < <(find "$moddir/kernel/drivers/media" -name '*.ko')
add_module() {
  local key=${1//-/_}
  [ -n "${loaded[$key]:-}" ] && return
  local path=${module_path[$key]:-}
  [ -n "$path" ] || fail "module $1 not in linux-image-$kver"
  local deps
  deps=$(tr '\0' '\n' < "$path" | sed -n 's/^depends=//p' | tr ',' ' ')
  for d in $deps; do add_module "$d"; done
  loaded[$key]=1
  order+=("$key")
}
add_module vivid

# The initramfs: busybox, the modules, the checker with its shared libraries, and /init.
rootfs="$work/rootfs"
rm -rf "$rootfs"
mkdir -p "$rootfs"/{bin,dev,proc,sys,run,tmp,modules}
cp /bin/busybox "$rootfs/bin/busybox"
for key in "${order[@]}"; do cp "${module_path[$key]}" "$rootfs/modules/$key.ko"; done
printf '%s\n' "${order[@]}" > "$rootfs/modules/order"
cp "$checker" "$rootfs/moccd-capture-check"
copy_libs() {
  ldd "$1" | grep -o '/[^ ]*' | while read -r lib; do
    mkdir -p "$rootfs$(dirname "$lib")"
    cp -L "$lib" "$rootfs$lib"
  done
}
copy_libs "$checker"
cat > "$rootfs/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in $(cat /modules/order); do
  [ "$m" = vivid ] || insmod /modules/$m.ko || echo "MOCCD_VM_RESULT insmod-$m FAIL"
done
run_vivid() {
  mode=$1; label=$2; shift 2
  insmod /modules/vivid.ko n_devs=3 node_types=0x1,0x1,0x1 multiplanar=$mode,$mode,$mode ||
    echo "MOCCD_VM_RESULT $label FAIL insmod vivid"
  n=0
  while [ ! -e /dev/video2 ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
  /moccd-capture-check v4l2 --label $label "$@" /dev/video0 /dev/video1 /dev/video2
  rmmod vivid
}
run_vivid 1 v4l2-single
run_vivid 2 v4l2-multi --multiplanar
echo MOCCD_VM_DONE
poweroff -f
INIT
chmod +x "$rootfs/init"
initrd="$work/initrd.cpio.gz"
(cd "$rootfs" && find . | busybox cpio -o -H newc 2> /dev/null | gzip -1 > "$initrd")
prepared=$(date +%s)

# Boot. No network device, no reboot, a hard time limit; qemu never outlives this script.
log="$work/console.log"
say "booting (log: $log)"
set +e
timeout --kill-after=5 240 qemu-system-x86_64 -m 512 -smp 1 -nographic -no-reboot -nic none \
  -monitor none -serial stdio -kernel "$vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init" < /dev/null > "$log" 2>&1
qemu_status=$?
set -e
finished=$(date +%s)
tr -d '\r' < "$log" | grep -E '^(camera |unplug |fatal |check failed|MOCCD_VM_)' || true

status=0
[ $qemu_status -eq 0 ] || { say "qemu exited with $qemu_status"; status=1; }
grep -q MOCCD_VM_DONE "$log" || { say "the VM did not finish its script"; status=1; }
for label in v4l2-single v4l2-multi; do
  line=$(tr -d '\r' < "$log" | grep "^MOCCD_VM_RESULT $label " | tail -n 1)
  case "$line" in
    *" PASS "*) ;;
    "") say "no result for $label"; status=1 ;;
    *) say "$label failed"; status=1 ;;
  esac
done
if tr -d '\r' < "$log" | grep -q "^MOCCD_VM_RESULT insmod"; then status=1; fi
say "prepare $((prepared - started)) s, VM $((finished - prepared)) s"
if [ $status -eq 0 ]; then say "passed"; else say "FAILED (console log: $log)"; fi
exit $status
