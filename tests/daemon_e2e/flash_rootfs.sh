#!/usr/bin/env bash
# The aarch64 package through scripts/flash.sh into a root file system directory, then its binaries
# run from there under qemu: --help, and a replay streamed to the packaged receiver on 127.0.0.1.
# A second flash checks the upgrade path (kept conffile, previous package kept for rollback).
# Usage: flash_rootfs.sh AARCH64_BUILD_DIR QEMU [QEMU_ARGS...]
set -euo pipefail
build_dir="$1"
shift
qemu=("$@")
source "$(dirname "$0")/common.sh"
repo="$(cd "$(dirname "$0")/../.." && pwd)"
begin_test
root="$work/rootfs"

echo "--- 1. flash into $root"
MOCCD_BUILD_DIR="$build_dir" "$repo/scripts/flash.sh" "$root"
for f in usr/bin/moccd-trackd usr/bin/moccd-recv lib/systemd/system/moccd-trackd.service \
         etc/moccd/moccd-trackd.yaml usr/share/doc/moccd-trackd/integration.md \
         var/cache/moccd/moccd-trackd_current.deb; do
  [ -e "$root/$f" ] || fail "$f missing in the root file system"
done
file -L "$root/usr/bin/moccd-trackd" | grep -q "ARM aarch64" || fail "moccd-trackd is not an aarch64 binary"
grep -q '^moccd:x:[0-9]*:44:' "$root/etc/passwd" || fail "postinst did not create the moccd user in video"
[ -L "$root/etc/systemd/system/multi-user.target.wants/moccd-trackd.service" ] || fail "service not enabled"
grep -q '^Type=notify' "$root/lib/systemd/system/moccd-trackd.service" || fail "unit is not Type=notify"
dpkg-deb -f "$root/var/cache/moccd/moccd-trackd_current.deb" Architecture | grep -qx arm64 || fail "package not arm64"

echo "--- 2. the installed binaries run under ${qemu[0]}"
"${qemu[@]}" "$root/usr/bin/moccd-trackd" --help | grep -q -- "--replay" || fail "moccd-trackd --help"
"${qemu[@]}" "$root/usr/bin/moccd-recv" --help > /dev/null || fail "moccd-recv --help"
# The installed example configuration parses on the target (it names devices this machine lacks,
# so only the parse is checked, through a replay that takes the file's tracker and output keys).
frames=12
make_key "$work/key"
make_sequence "$work/seq" "$frames"
"${qemu[@]}" "$root/usr/bin/moccd-recv" --key "$work/key" --port 0 --port-file "$work/port" \
  --until-shutdown --idle-ms 60000 --quiet --csv "$work/stream.csv" 2> "$work/recv.log" &
recv_pid=$!
pids+=("$recv_pid")
wait_for_file "$work/port" 30 || fail "receiver under qemu did not start"
sed -e "s|^hal: v4l2|hal: file|" -e "s|key_file: .*|key_file: $work/key|" \
    -e "s|session_file: .*|session_file: $work/session|" \
    -e "s|destination: .*|destination: 127.0.0.1:$(cat "$work/port")|" \
    "$root/etc/moccd/moccd-trackd.yaml" > "$work/config.yaml"
"${qemu[@]}" "$root/usr/bin/moccd-trackd" --replay "$work/seq" --config "$work/config.yaml" \
  2> "$work/trackd.log" || { cat "$work/trackd.log" >&2; fail "replay under qemu failed"; }
wait_pid "$recv_pid" 30
cat "$work/trackd.log" "$work/recv.log"
[ "$(summary_field "$work/recv.log" gaps)" = 0 ] || fail "gaps in the stream"
[ "$(summary_field "$work/recv.log" rejected)" = 0 ] || fail "datagrams rejected"
accepted=$(summary_field "$work/recv.log" accepted)
[ "$accepted" -ge $((frames + 1)) ] || fail "only $accepted datagrams for $frames frames"
[ -s "$work/session" ] || fail "no session file written"

echo "--- 3. a second flash keeps an edited configuration and the previous package"
echo "# edited on the head" >> "$root/etc/moccd/moccd-trackd.yaml"
cp "$root/var/cache/moccd/moccd-trackd_current.deb" "$work/again.deb"
MOCCD_BUILD_DIR="$build_dir" MOCCD_PACKAGE="$work/again.deb" \
  "$repo/scripts/flash.sh" "$root" > /dev/null
tail -n 1 "$root/etc/moccd/moccd-trackd.yaml" | grep -q "edited on the head" || fail "conffile overwritten"
[ -f "$root/etc/moccd/moccd-trackd.yaml.dpkg-dist" ] || fail "new conffile not put beside"
[ -f "$root/var/cache/moccd/moccd-trackd_previous.deb" ] || fail "previous package not kept"
[ "$(grep -c '^moccd:' "$root/etc/passwd")" = 1 ] || fail "user created twice"

echo "PASS: aarch64 package in a root file system"
