#!/usr/bin/env bash
# Tests the capture backends against the kernel's own virtual drivers: boots Debian's kernel under
# qemu-system-x86_64 (software emulation, no KVM, no network) with a small initramfs holding
# busybox, the media modules and moccd-capture-check, which captures from three vivid devices
# through the V4L2 backend (single-planar, then multi-planar) and, where the libcamera backend is
# built, from vimc through libcamera (vimc is not in Debian's kernel: it is built here as an
# out-of-tree module from linux-source with the matching linux-headers). Each prints one result
# line; the host reads them from the serial console and fails on a missing or failed result.
#
# Usage: scripts/vm-capture-test.sh [path/to/moccd-capture-check]
#   MOCCD_VM_TEST=skip   skips the test (said so on the output, exit 0)
#   MOCCD_VM_LIBCAMERA_LOG='*:DEBUG'   libcamera's log levels inside the VM (default '*:ERROR')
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

# The libcamera part runs where the host build has the libcamera backend.
with_libcamera=0
if grep -q '^LIBCAMERA_FOUND:INTERNAL=1' "$root/build/host/CMakeCache.txt" 2>/dev/null; then
  with_libcamera=1
fi

# Host tools: qemu and a static busybox for the initramfs; for vimc the kernel's headers and
# source (same version as the image) and libcamera's IPA modules.
packages=(qemu-system-x86 busybox-static)
[ $with_libcamera -eq 0 ] || packages+=("linux-headers-$kver" linux-source-6.1 libcamera-ipa)
need=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  say "installing ${need[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" > /dev/null ||
    fail "cannot install ${need[*]} from the apt archive"
fi

# vimc, built out of tree from the source package with the image's headers, cached per version.
# The build (mostly decompressing the source tarball) runs in the background while the kernel
# image is fetched and unpacked.
vimc_ko=""
vimc_job=""
if [ $with_libcamera -eq 1 ]; then
  source_version=$(dpkg-query -W -f='${Version}' linux-source-6.1)
  headers_version=$(dpkg-query -W -f='${Version}' "linux-headers-$kver")
  [ "$source_version" = "$headers_version" ] ||
    fail "linux-source-6.1 $source_version does not match linux-headers-$kver $headers_version"
  vdir="$work/vimc-$kver-$source_version"
  vimc_ko="$vdir/vimc.ko"
  if [ ! -f "$vimc_ko" ]; then
    say "building vimc from linux-source-6.1 $source_version"
    rm -rf "$vdir" && mkdir -p "$vdir/src"
    (
      tar -xJf /usr/src/linux-source-6.1.tar.xz -C "$vdir/src" --strip-components=5 \
        --wildcards 'linux-source-6.1/drivers/media/test-drivers/vimc/*' &&
        make -s -C "/usr/src/linux-headers-$kver" M="$vdir/src" CONFIG_VIDEO_VIMC=m modules \
          -j "$(nproc)" && cp "$vdir/src/vimc.ko" "$vimc_ko"
    ) > "$vdir/build.log" 2>&1 &
    vimc_job=$!
    trap '[ -z "$vimc_job" ] || kill "$vimc_job" 2> /dev/null || true' EXIT
  fi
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

if [ -n "$vimc_job" ]; then
  wait "$vimc_job" || { cat "$vdir/build.log"; vimc_job=""; fail "vimc does not build"; }
  vimc_job=""
fi
[ -z "$vimc_ko" ] || grep -aq "vermagic=$kver " "$vimc_ko" || fail "vimc.ko was not built for $kver"

# Modules in load order: the package has no modules.dep, so follow each module's depends= field.
declare -A module_path=() loaded=()
order=()
while IFS= read -r path; do
  name=${path##*/}
  name=${name%.ko}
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
if [ -n "$vimc_ko" ]; then
  for d in $(tr '\0' '\n' < "$vimc_ko" | sed -n 's/^depends=//p' | tr ',' ' '); do add_module "$d"; done
fi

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
if [ -n "$vimc_ko" ]; then
  cp "$vimc_ko" "$rootfs/modules/vimc.ko"
  # libcamera's IPA modules (signed, loaded in-process), their proxies and data.
  ipa=/usr/lib/x86_64-linux-gnu/libcamera
  mkdir -p "$rootfs$ipa" "$rootfs/usr/share"
  cp -a "$ipa"/ipa_vimc.so* "$ipa"/vimc_ipa_proxy "$rootfs$ipa/"
  cp -a /usr/share/libcamera "$rootfs/usr/share/"
  copy_libs "$ipa/ipa_vimc.so"
  copy_libs "$ipa/vimc_ipa_proxy"
fi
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
if [ -f /modules/vimc.ko ]; then
  insmod /modules/vimc.ko || echo "MOCCD_VM_RESULT libcamera-vimc FAIL insmod vimc"
  n=0
  while [ ! -e /dev/media0 ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
  # No udev here: libcamera takes a node as ready once udev's database says it is initialised.
  mkdir -p /run/udev/data
  for node in /sys/class/video4linux/* /sys/bus/media/devices/*; do
    [ -f "$node/dev" ] && echo "I:1" > "/run/udev/data/c$(cat "$node/dev")"
  done
  LIBCAMERA_LOG_LEVELS=$(cat /libcamera-log-levels) /moccd-capture-check libcamera --label libcamera-vimc
fi
echo MOCCD_VM_DONE
poweroff -f
INIT
chmod +x "$rootfs/init"
echo "${MOCCD_VM_LIBCAMERA_LOG:-*:ERROR}" > "$rootfs/libcamera-log-levels"  # e.g. '*:DEBUG'
initrd="$work/initrd.cpio.gz"
(cd "$rootfs" && find . | busybox cpio -o -H newc 2> /dev/null | gzip -1 > "$initrd")
prepared=$(date +%s)

# Boot. No network device, no reboot, a hard time limit; qemu never outlives this script.
log="$work/console.log"
say "booting (log: $log)"
set +e
[ -n "${MOCCD_VM_PREPARE_ONLY:-}" ] && exit 0
timeout --kill-after=5 240 qemu-system-x86_64 -m 512 -smp 1 -nographic -no-reboot -nic none \
  -monitor none -serial stdio -kernel "$vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init" < /dev/null > "$log" 2>&1
qemu_status=$?
set -e
finished=$(date +%s)
tr -d '\r' < "$log" | grep -E '^(camera |libcamera |refused |unplug |fatal |check failed|MOCCD_VM_)' || true

status=0
[ $qemu_status -eq 0 ] || { say "qemu exited with $qemu_status"; status=1; }
grep -q MOCCD_VM_DONE "$log" || { say "the VM did not finish its script"; status=1; }
labels=(v4l2-single v4l2-multi)
[ $with_libcamera -eq 0 ] || labels+=(libcamera-vimc)
[ $with_libcamera -eq 1 ] || say "libcamera backend not built (no libcamera-dev): vimc part skipped"
for label in "${labels[@]}"; do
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
