#!/usr/bin/env bash
# Tests the capture backends and the daemon against the kernel's own virtual drivers: boots
# Debian's kernel under qemu-system-x86_64 (software emulation, no KVM, no network but loopback)
# with a small initramfs holding busybox, the media modules, moccd-capture-check, moccd-trackd and
# moccd-recv (stripped, with their shared libraries). Inside:
#  - moccd-capture-check captures from three vivid devices through the V4L2 backend (single-, then
#    multi-planar): formats, timestamps, pairing, drops, and the faults vivid can inject (unplug,
#    fatal streaming error, a silent camera, a refused STREAMON on reopen, a refused QBUF);
#  - moccd-trackd runs with hal: v4l2 on three vivid cameras (camera 1 unplugged half-way) and
#    moccd-recv verifies its stream over loopback;
#  - where the libcamera backend is built: moccd-trackd with hal: libcamera on vimc with vimc
#    removed under it (exit 0 on SIGTERM, a camera_lost alert), the capture check on vimc, and
#    vimc removed under the capture check (vimc is not in Debian's kernel: it is built here as an
#    out-of-tree module from linux-source with the matching linux-headers).
# Each check prints result lines; the host reads them from the serial console and fails on a
# missing or failed result.
#
# Usage: scripts/vm-capture-test.sh [path/to/moccd-capture-check]   (moccd-trackd and moccd-recv
#        from the same build tree)
#   MOCCD_VM_TEST=skip   skips the test (said so on the output, exit 0)
#   MOCCD_VM_LIBCAMERA_LOG='*:DEBUG'   libcamera's log levels inside the VM (default '*:ERROR')
#   MOCCD_VM_ROUNDS=N    boots the VM N times, each run checked (default 1): to catch a rare
#                        race, e.g. 30 (console logs console-1.log ... in build/vm)
# Needs root for apt-get (sudo otherwise). Downloads and builds are cached under build/vm.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
work="$root/build/vm"
checker="${1:-$root/build/host/src/tools/moccd-capture-check/moccd-capture-check}"
# The daemon and the receiver come from the checker's build tree.
tools=$(dirname "$(dirname "$checker")")
trackd="$tools/moccd-trackd/moccd-trackd"
recv="$tools/moccd-recv/moccd-recv"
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

if [ ! -x "$checker" ] || [ ! -x "$trackd" ] || [ ! -x "$recv" ]; then
  say "building moccd-capture-check, moccd-trackd and moccd-recv"
  cmake --preset host > /dev/null
  cmake --build --preset host --target moccd-capture-check moccd-trackd moccd-recv > /dev/null
fi
for tool in "$checker" "$trackd" "$recv"; do [ -x "$tool" ] || fail "no binary at $tool"; done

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
cp "$trackd" "$rootfs/moccd-trackd"
cp "$recv" "$rootfs/moccd-recv"
# Debug symbols are no use in the VM and only make the image larger and slower to pack.
strip --strip-unneeded "$rootfs"/moccd-*
copy_libs "$trackd"
copy_libs "$recv"
if [ -n "$vimc_ko" ]; then
  strip --strip-debug -o "$rootfs/modules/vimc.ko" "$vimc_ko"
  # libcamera's IPA modules (signed, loaded in-process), their proxies and data.
  ipa=/usr/lib/x86_64-linux-gnu/libcamera
  mkdir -p "$rootfs$ipa" "$rootfs/usr/share"
  cp -a "$ipa"/ipa_vimc.so* "$ipa"/vimc_ipa_proxy "$rootfs$ipa/"
  cp -a /usr/share/libcamera "$rootfs/usr/share/"
  copy_libs "$ipa/ipa_vimc.so"
  copy_libs "$ipa/vimc_ipa_proxy"
fi
# The tracking daemon's files: a rig of three 320x180 cameras in a row looking along +z (vivid's
# images are test patterns, so the geometry only has to be valid), the configuration the board
# uses with VM sizes, and a stream key only root may read.
mkdir -p "$rootfs/trackd"
{
  echo "version: 1"
  echo "cameras:"
  for c in 0 1 2; do
    cat <<YAML
  - name: cam$c
    resolution: [320, 180]
    intrinsics: [300.0, 300.0, 159.5, 89.5]
    distortion: [0.0, 0.0, 0.0, 0.0, 0.0]
    T_cam_world: [1, 0, 0, $(echo "0.2 0.0 -0.2" | cut -d' ' -f$((c + 1))),
                  0, 1, 0, 0,
                  0, 0, 1, 0,
                  0, 0, 0, 1]
YAML
  done
} > "$rootfs/trackd/rig.yaml"
# daemon_config RIG CAMERA_MASK: the board's configuration but for the rig, the cameras used and
# the health timing of a slow emulated CPU; the capture section follows.
daemon_config() {
  cat <<YAML
version: 1
rig_format: rig_yaml
rig: $1
person: {forearm_length: 0.27, hand_length: 0.19}
initial_pose: [-0.2, 0.0, 1.2, 0.0, 0.0, 0.0, 0.0, 0.045, 0.042]
tracker:
  filters: [ca, cv, cp]
  parallel_instances: true
  camera_mask: $2
  moccd: {samples_per_camera: 24, max_iterations: 8}   # less work a frame for the emulated CPU
output:
  destination: 127.0.0.1:47800
  key_file: /trackd/key
health:
  stall_timeout_ms: 5000   # one emulated CPU tracks a frame in well over the board's 500 ms
  status_interval_ms: 200
  # No max_skew_ms: vivid runs free (no trigger), and the screen's default follows the pairing
  # (half a period, 100 ms at 5 fps), so a camera reopened out of phase rejoins the set.
YAML
}
{
  daemon_config /trackd/rig.yaml 7
  cat <<'YAML'
hal: v4l2
v4l2:
  devices: [/dev/video0, /dev/video1, /dev/video2]
  width: 320
  height: 180
  fps: 5          # vivid runs free: at 5 fps its streams' phases lie well within half a period
  eof_offset_ms: 180   # vivid stamps the end of frame 9/10 of a period after the fill (its exposure)
YAML
} > "$rootfs/trackd/v4l2.yaml"
# vimc through libcamera: one 600x480 camera (libcamera 0.0.3 lists one), its own one-camera rig.
cat > "$rootfs/trackd/vimc-rig.yaml" <<'YAML'
version: 1
cameras:
  - name: vimc
    resolution: [600, 480]
    intrinsics: [560.0, 560.0, 299.5, 239.5]
    distortion: [0.0, 0.0, 0.0, 0.0, 0.0]
    T_cam_world: [1, 0, 0, 0.2,
                  0, 1, 0, 0,
                  0, 0, 1, 0,
                  0, 0, 0, 1]
YAML
{
  daemon_config /trackd/vimc-rig.yaml 1
  echo "hal: libcamera"
  echo "libcamera: {cameras: [any], width: 600, height: 480}"
} > "$rootfs/trackd/libcamera.yaml"
(umask 077 && od -An -tx1 -N32 /dev/urandom | tr -d ' \n' > "$rootfs/trackd/key")
cat > "$rootfs/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
stage() { echo "MOCCD_VM_STAGE $1 $(cut -d' ' -f1 /proc/uptime)"; }  # seconds since boot
stage boot
for m in $(cat /modules/order); do
  [ "$m" = vivid ] || insmod /modules/$m.ko || echo "MOCCD_VM_RESULT insmod-$m FAIL"
done
run_vivid() {
  mode=$1; label=$2; shift 2
  insmod /modules/vivid.ko n_devs=3 node_types=0x1,0x1,0x1 multiplanar=$mode,$mode,$mode ||
    echo "MOCCD_VM_RESULT $label FAIL insmod vivid"
  n=0
  while [ ! -e /dev/video2 ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
  timeout -s KILL 120 /moccd-capture-check v4l2 --label $label "$@" /dev/video0 /dev/video1 /dev/video2 ||
    echo "$label: exit status $?"
  rmmod vivid
}
run_vivid 1 v4l2-single
stage v4l2-single
run_vivid 2 v4l2-multi --multiplanar
stage v4l2-multi
# The daemon as on the board (hal v4l2, single-planar vivid), its stream verified by moccd-recv;
# half-way camera 1 is unplugged (vivid's Disconnect) and must come back while the daemon runs.
# The daemon's status lines (every 200 ms) carry its counters; count NAME LOG is the last one.
count() { sed -n "s/.* $1=\([0-9]*\) .*/\1/p" "$2" | tail -n 1; }
tracked() { count tracked "$1"; }
alerts() { count alerts "$1"; }
# proc_state DIR: the state letter of /proc/PID or /proc/PID/task/TID (R, S, D, Z, ...); the
# name before it may hold spaces, so it is cut after its closing parenthesis.
proc_state() { sed 's/.*) //' "$1/stat" 2> /dev/null | cut -d' ' -f1; }
# running PID: the process has not exited (a zombie, exited but not yet waited for, has).
running() {
  state=$(proc_state /proc/$1)
  [ -n "$state" ] && [ "$state" != Z ]
}
exited() { ! running $pid; }  # the daemon of run_trackd
# wait_for TEST ARG PID SECONDS: polls the shell function TEST (given ARG) until it succeeds;
# fails when the process PID has exited or the time is up. The time is the clock's: on the
# emulated CPU one poll (a few forks) takes far longer than its 0.1 s sleep, so counting polls
# stretched 60 s to several minutes.
uptime_s() { cut -d. -f1 /proc/uptime; }
wait_for() {
  deadline=$(($(uptime_s) + $4))
  until "$1" "$2"; do
    running "$3" || { "$1" "$2"; return; }
    [ "$(uptime_s)" -lt $deadline ] || return 1
    sleep 0.1
  done
}
# wait_count NAME LOG PID COUNT SECONDS: the counter NAME reaches COUNT.
wait_count() {
  want_name=$1; want_count=$4
  wait_for count_reached "$2" "$3" "$5"
}
count_reached() { c=$(count $want_name "$1"); [ "${c:-0}" -ge "$want_count" ]; }
# wait_complete LOG PID COUNT SECONDS: COUNT tracked frames since the daemon's count of
# incomplete sets last rose, that is every camera back for that long. A camera's return takes
# as long as its reopening, which on the emulated CPU beside a host compile took from under one
# to more than two seconds; a fixed number of frames after the fault raced it.
wait_complete() {
  last=$(count incomplete "$1"); mark=$(tracked "$1"); want_count=$3
  wait_for complete_for "$1" "$2" "$4"
}
complete_for() {
  i=$(count incomplete "$1"); t=$(tracked "$1")
  if [ "${i:-0}" != "${last:-0}" ]; then last=$i; mark=$t; fi
  [ $((${t:-0} - ${mark:-0})) -ge "$want_count" ]
}
# released DEVICE: the daemon holds no file of DEVICE open.
released() {
  for fd in /proc/$pid/fd/*; do [ "$(readlink "$fd")" != "$1" ] || return 1; done
}
# run_trackd LABEL CONFIG FRAMES [FAULT]: FRAMES tracked frames, then the fault: either
# DEVICE CONTROL VALUE (a vivid control; FRAMES more frames must follow) or unbind FILE VALUE (the
# device removed for good; the daemon must raise an alert), then SIGTERM.
run_trackd() {
  label=$1; config=$2; frames=$3; shift 3
  /moccd-recv --key /trackd/key --port 47800 --until-shutdown --quiet --idle-ms 30000 \
    --csv /tmp/$label.csv 2> /tmp/$label.recv &
  recv=$!
  n=0
  while ! grep -q listening /tmp/$label.recv 2> /dev/null && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
  t0=$(cut -d' ' -f1 /proc/uptime)
  /moccd-trackd --config $config 2> /tmp/$label.log &
  pid=$!
  wait_count tracked /tmp/$label.log $pid $frames 30 || echo "$label: not $frames frames within 30 s"
  if [ "${1:-}" = unbind ]; then
    alerts_before=$(alerts /tmp/$label.log)
    fault_at=$(tracked /tmp/$label.log)
    echo "$3" > "$2"
    t_fault=$(cut -d' ' -f1 /proc/uptime)
    wait_count alerts /tmp/$label.log $pid $((${alerts_before:-0} + 1)) 30 ||
      echo "$label: no alert within 30 s of the removal"
    echo "$label fault_at_tracked=$fault_at alert_after_s=$(echo "$t_fault $(cut -d' ' -f1 /proc/uptime)" |
      awk '{printf "%.1f", $2 - $1}')"
  elif [ $# -gt 0 ]; then
    # vivid brings a disconnected device back when its last open file is closed, but decides that
    # in each close without excluding the others': the setter and the daemon closing at once could
    # each see the other still open, and the camera never came back (5 runs in about 55).
    # So this shell holds the device open across the fault and closes it last: after the daemon
    # has let go of it and a second has passed for the daemon's close to finish in the driver.
    # ('command': a failed redirection of exec itself would end this shell, which is init.)
    command exec 9< "$1" || echo "$label: cannot hold $1 open"
    /moccd-capture-check control "$@" | sed "s/^/$label fault: /"
    fault_at=$(tracked /tmp/$label.log)
    wait_for released "$1" $pid 30 || echo "$label: the daemon still holds $1 30 s after the fault"
    sleep 1
    exec 9<&-
    wait_count tracked /tmp/$label.log $pid $((fault_at + frames)) 30 ||
      echo "$label: not $frames frames after the fault within 30 s"
    wait_complete /tmp/$label.log $pid $frames 30 ||
      echo "$label: not $frames complete sets after the fault within 30 s"
    echo "$label fault_at_tracked=$fault_at"
  fi
  t_stop=$(cut -d' ' -f1 /proc/uptime)
  kill -TERM $pid
  # A daemon that does not stop is a failure of its own, with where its threads wait, not a hung VM.
  wait_for exited /dev/null $pid 30 ||
    { echo "$label: still running 30 s after SIGTERM, killed; its threads (name state wchan):"
      for t in /proc/$pid/task/*; do
        echo "$label thread: $(cat $t/comm) $(proc_state $t) $(cat $t/wchan)"
      done
      kill -KILL $pid; }
  wait $pid
  status=$?
  t1=$(cut -d' ' -f1 /proc/uptime)
  wait $recv
  grep -v '^moccd-trackd: frames=' /tmp/$label.log | sed "s/^/$label daemon: /" | head -n 20
  grep '^moccd-trackd: frames=' /tmp/$label.log | tail -n 1 | sed "s/^/$label daemon: last status: /"
  sed "s/^/$label recv: /" /tmp/$label.recv
  echo "MOCCD_VM_CSV_BEGIN $label"
  cut -d, -f2,3,6,7,8,36,39,40 /tmp/$label.csv
  echo "MOCCD_VM_CSV_END $label"
  echo "MOCCD_VM_TRACKD $label exit=$status tracked_at_stop=$(tracked /tmp/$label.log)" \
    "$(echo "$t0 $t_stop $t1" | awk '{printf "run_s=%.1f stop_s=%.1f", $2 - $1, $3 - $2}')"
}
ip link set lo up
insmod /modules/vivid.ko n_devs=3 node_types=0x1,0x1,0x1 multiplanar=1,1,1 ||
  echo "MOCCD_VM_RESULT trackd-v4l2 FAIL insmod vivid"
n=0
while [ ! -e /dev/video2 ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
run_trackd trackd-v4l2 /trackd/v4l2.yaml 5 /dev/video1 Disconnect 1
rmmod vivid
stage trackd-v4l2
# No udev here: libcamera takes a node as ready once udev's database says it is initialised.
load_vimc() {
  insmod /modules/vimc.ko || echo "MOCCD_VM_RESULT libcamera-vimc FAIL insmod vimc"
  n=0
  while [ ! -e /dev/media0 ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
  rm -rf /run/udev/data && mkdir -p /run/udev/data
  for node in /sys/class/video4linux/* /sys/bus/media/devices/*; do
    [ -f "$node/dev" ] && echo "I:1" > "/run/udev/data/c$(cat "$node/dev")"
  done
}
vimc_unbind="/sys/bus/platform/drivers/vimc/unbind vimc.0"
if [ -f /modules/vimc.ko ]; then
  load_vimc
  export LIBCAMERA_LOG_LEVELS=$(cat /libcamera-log-levels)
  stage vimc-load
  # The daemon on vimc; after 5 frames vimc is removed under libcamera (its platform device
  # unbound), and the daemon must say so and still stop cleanly on SIGTERM.
  run_trackd trackd-libcamera /trackd/libcamera.yaml 5 unbind $vimc_unbind
  stage trackd-libcamera
  rmmod vimc && load_vimc
  timeout -s KILL 60 /moccd-capture-check libcamera --label libcamera-vimc ||
    echo "libcamera-vimc: exit status $?"
  stage libcamera-vimc
  # vimc removed under the capture check: reported with the camera's id, then stop() returns.
  timeout -s KILL 30 /moccd-capture-check libcamera --label libcamera-unplug \
    --unplug /sys/bus/platform/drivers/vimc/unbind=vimc.0 ||
    echo "libcamera-unplug: exit status $?"
  stage libcamera-unplug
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
[ -n "${MOCCD_VM_PREPARE_ONLY:-}" ] && exit 0
vm_limit_s=240  # for one run, which took 42 to 60 s here and 47 s in CI
rounds=${MOCCD_VM_ROUNDS:-1}
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || fail "MOCCD_VM_ROUNDS must be a positive whole number, not '$rounds'"
# boot LOG: one run of the VM's script, its serial console in LOG; sets qemu_status.
boot() {
  set +e
  timeout --kill-after=5 $vm_limit_s qemu-system-x86_64 -m 512 -smp 1 -nographic -no-reboot -nic none \
    -monitor none -serial stdio -kernel "$vmlinuz" -initrd "$initrd" \
    -append "console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init" < /dev/null > "$1" 2>&1
  qemu_status=$?
  set -e
}

# The daemon's runs, from its summary, the receiver's summary and the stream (CSV columns: sequence,
# frame, state, pose_valid, alert, confirmation, camera_mask, cameras_used): exit 0 on SIGTERM, at
# least FRAMES tracked (twice that with a fault), every datagram verified, gap-free and counted
# (poses + alerts + the shutdown datagram), no valid pose on vivid's test pattern, the shutdown
# datagram last; no capture stamp later than its acquisition and the latency within the stall
# timeout; with a fault a camera_lost alert, then sets with every camera again.
field() { { grep -o " $2=[0-9]*" <<< "$1" || true; } | head -n 1 | cut -d= -f2; }
last_line() { { grep "$1" <<< "$console_text" || true; } | tail -n 1; }  # of this run's console
# failed WHY: one reason the run fails, said now and kept for the last line (the one a CI
# summary shows).
failures=()
failed() { say "$of_round$1"; failures+=("$of_round$1"); }
check_trackd() {  # LABEL FRAMES CAMERA_MASK FAULT (0 none, 1 a camera lost and back, 2 lost for good)
  local label=$1 frames=$2 full_mask=$3 fault=$4
  local result summary received csv problems=()
  result=$(last_line "^MOCCD_VM_TRACKD $label ")
  summary=$(last_line "^$label daemon: moccd-trackd: summary:")
  received=$(last_line "^$label recv: moccd-recv: accepted=")
  csv=$(sed -n "/^MOCCD_VM_CSV_BEGIN $label\$/,/^MOCCD_VM_CSV_END $label\$/p" <<< "$console_text" |
    sed '1,2d;$d')
  if [ -z "$result" ] || [ -z "$summary" ] || [ -z "$received" ]; then
    failed "no complete result for $label"
    return
  fi
  local tracked published alerts sequence accepted rows valid
  tracked=$(field "$summary" tracked)
  published=$(field "$summary" published)
  alerts=$(field "$summary" alerts)
  sequence=$(field "$summary" last_sequence)
  accepted=$(field "$received" accepted)
  rows=$(grep -c . <<< "$csv" || true)
  valid=$(awk -F, '$4 == 1' <<< "$csv" | grep -c . || true)
  [ "$(field "$result" exit)" = 0 ] || problems+=("exit status $(field "$result" exit) on SIGTERM")
  local want=$frames
  [ "$fault" != 1 ] || want=$((2 * frames))
  [ "${tracked:-0}" -ge "$want" ] || problems+=("tracked ${tracked:-0} < $want")
  [ "$(field "$received" rejected)" = 0 ] || problems+=("the receiver rejected datagrams")
  [ "$(field "$received" gaps)" = 0 ] || problems+=("sequence gaps")
  [ "$accepted" = "$sequence" ] || problems+=("accepted $accepted, the daemon sent $sequence")
  [ "$sequence" = $((${published:-0} + ${alerts:-0} + 1)) ] ||
    problems+=("$sequence datagrams != $published poses + $alerts alerts + shutdown")
  [ "$rows" = "$accepted" ] || problems+=("csv rows $rows != accepted $accepted")
  [ "$valid" = 0 ] || problems+=("$valid valid poses on a test pattern")
  [ "$(tail -n 1 <<< "$csv" | cut -d, -f5)" = shutdown ] || problems+=("last datagram not shutdown")
  # Capture stamps on this machine's clock, none after the frame was acquired (for vivid: with its
  # end-of-frame offset taken off), and a latency within the stall timeout, never wrapped.
  [ "$(field "$summary" stamps_ahead)" = 0 ] ||
    problems+=("$(field "$summary" stamps_ahead) capture stamps later than their acquisition")
  [ "$(field "$summary" max)" -lt 5000 ] 2> /dev/null || problems+=("latency max $(field "$summary" max) ms")
  if [ "$fault" = 1 ]; then
    awk -F, -v full="$full_mask" '
      $5 == "camera_lost" { lost = NR }
      $5 == "none" && $7 == full && lost && NR > lost { back = 1 }
      END { exit !(lost && back) }' <<< "$csv" || problems+=("no camera_lost alert, then every camera back")
  fi
  if [ "$fault" = 2 ]; then
    awk -F, '$5 == "none" { pose = 1 } $5 == "camera_lost" && pose { lost = 1 } END { exit !lost }' \
      <<< "$csv" || problems+=("no camera_lost alert after the removal")
  fi
  say "$label: tracked=$tracked published=$published alerts=$alerts datagrams=$sequence" \
    "accepted=$accepted valid=$valid $(grep -o 'run_s=.*' <<< "$result")"
  local p
  for p in "${problems[@]}"; do failed "$label: $p"; done
}

labels=(v4l2-single v4l2-multi)
[ $with_libcamera -eq 0 ] || labels+=(libcamera-vimc libcamera-unplug)
[ $with_libcamera -eq 1 ] || say "libcamera backend not built (no libcamera-dev): vimc part skipped"
failed_rounds=0
for round in $(seq 1 "$rounds"); do
  log="$work/console.log"
  of_round=""
  [ "$rounds" -eq 1 ] || { log="$work/console-$round.log"; of_round="round $round: "; }
  say "${of_round}booting (log: $log)"
  boot "$log"
  finished=$(date +%s)
  console_text=$(tr -d '\r' < "$log")
  grep -E '^(camera |libcamera |libcamera-unplug|refused |unplug |fatal |silent |check failed|MOCCD_VM_(RESULT|TRACKD|DONE)|trackd-[a-z0-9]* (fault|daemon|recv|thread)|trackd-[a-z0-9]*: |(v4l2|libcamera)-[a-z]*: exit status)' \
    <<< "$console_text" || true
  before=${#failures[@]}
  [ $qemu_status -ne 124 ] || failed "the VM was killed at its $vm_limit_s s limit"
  [ $qemu_status -eq 0 ] || [ $qemu_status -eq 124 ] || failed "qemu exited with $qemu_status"
  grep -q '^MOCCD_VM_DONE' <<< "$console_text" ||
    failed "the VM did not finish its script (last stage: $(grep -o 'MOCCD_VM_STAGE [^ ]*' <<< "$console_text" |
      tail -n 1 | cut -d' ' -f2))"
  for label in "${labels[@]}"; do
    line=$(last_line "^MOCCD_VM_RESULT $label ")
    case "$line" in
      *" PASS "*) ;;
      "") failed "no result for $label" ;;
      *) failed "$label failed" ;;
    esac
  done
  if grep -q "^MOCCD_VM_RESULT insmod" <<< "$console_text"; then failed "a module did not load"; fi
  check_trackd trackd-v4l2 5 7 1
  [ $with_libcamera -eq 0 ] || check_trackd trackd-libcamera 5 1 2
  # Where the VM's time went: each stage's seconds, from the marks the VM printed.
  say "stages (s): $(grep -o 'MOCCD_VM_STAGE .*' <<< "$console_text" |
    awk '{ printf "%s%s=%.1f", sep, $2, $3 - last; sep = " "; last = $3 }')"
  [ ${#failures[@]} -eq "$before" ] || failed_rounds=$((failed_rounds + 1))
done

outcome="passed"
if [ ${#failures[@]} -gt 0 ]; then
  outcome=$(printf '%s; ' "${failures[@]}")
  outcome="FAILED: ${outcome:0:400}"
  outcome=${outcome%; }
fi
[ "$rounds" -eq 1 ] || outcome="$outcome ($failed_rounds of $rounds rounds failed)"
say "prepare $((prepared - started)) s, VM $((finished - prepared)) s: $outcome"
[ ${#failures[@]} -eq 0 ] || { say "FAILED (console logs in $work)"; exit 1; }
say "passed"
