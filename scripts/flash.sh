#!/usr/bin/env bash
# Builds the sensor head's Debian package (aarch64) and puts it on a target.
#
#   scripts/flash.sh user@host     copies the package over ssh, installs it with dpkg, restarts
#                                  moccd-trackd and checks that systemd reports it active (ready)
#   scripts/flash.sh DIR           installs into a root file system in DIR (an image being built):
#                                  unpacks the package and runs its maintainer script against DIR
#
# Environment: MOCCD_BUILD_DIR (default build/aarch64) the configured aarch64 build tree;
# MOCCD_PACKAGE a .deb to use instead of building one; SSH_OPTS extra options for ssh and scp.
# The target keeps the installed package as /var/cache/moccd/moccd-trackd_current.deb and the one
# before as moccd-trackd_previous.deb (docs/integration.md: rolling back).
set -euo pipefail
script="$(realpath "$0")"
cd "$(dirname "$script")/.."

if [ $# -ne 1 ] || [ "$1" = "--help" ]; then
  sed -n '2,12p' "$script" | sed 's/^# \{0,1\}//'
  [ $# -eq 1 ] && exit 0 || exit 2
fi
target="$1"
build_dir="${MOCCD_BUILD_DIR:-build/aarch64}"

package="${MOCCD_PACKAGE:-}"
if [ -z "$package" ]; then
  echo "flash: building the aarch64 package in $build_dir"
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then cmake --preset aarch64 > /dev/null; fi
  cmake --build "$build_dir" -j2 --target moccd-trackd moccd-recv
  (cd "$build_dir" && cpack -G DEB > /dev/null)
  package=$(ls -t "$build_dir"/packages/moccd-trackd_*_arm64.deb | head -n 1)
fi
[ -f "$package" ] || { echo "flash: no package at '$package'" >&2; exit 1; }
name=$(basename "$package")
echo "flash: package $name"

if [[ "$target" == */* || -d "$target" ]]; then
  # A root file system on this machine. dpkg --root would run the maintainer scripts inside it,
  # which needs the target's shell and tools for a foreign architecture; instead the files are
  # unpacked and the package's own postinst runs here with DPKG_ROOT pointing at the tree.
  root=$(mkdir -p "$target" && cd "$target" && pwd)
  control=$(mktemp -d)
  trap 'rm -rf "$control"' EXIT
  dpkg-deb -e "$package" "$control"
  if [ -f "$root/etc/moccd/moccd-trackd.yaml" ]; then
    # A conffile the integrator edited is kept, as dpkg does; the new one goes beside it.
    keep=$(mktemp)
    cp -p "$root/etc/moccd/moccd-trackd.yaml" "$keep"
  fi
  cache="$root/var/cache/moccd"
  mkdir -p "$cache"
  if [ -f "$cache/moccd-trackd_current.deb" ]; then
    mv "$cache/moccd-trackd_current.deb" "$cache/moccd-trackd_previous.deb"
  fi
  cp "$package" "$cache/moccd-trackd_current.deb"
  dpkg-deb -x "$package" "$root"
  if [ -n "${keep:-}" ]; then
    if ! cmp -s "$keep" "$root/etc/moccd/moccd-trackd.yaml"; then
      mv "$root/etc/moccd/moccd-trackd.yaml" "$root/etc/moccd/moccd-trackd.yaml.dpkg-dist"
      mv "$keep" "$root/etc/moccd/moccd-trackd.yaml"
    else
      rm -f "$keep"
    fi
  fi
  DPKG_ROOT="$root" sh "$control/postinst" configure
  echo "flash: installed into $root"
  exit 0
fi

# A sensor head over ssh. sudo only where the remote user is not root.
ssh_opts=(${SSH_OPTS:-} -o BatchMode=yes -o ConnectTimeout=10)
remote() { ssh "${ssh_opts[@]}" "$target" "$@"; }
sudo_cmd=$(remote 'if [ "$(id -u)" -ne 0 ]; then echo sudo; fi')
remote "mkdir -p /tmp/moccd-flash"
scp "${ssh_opts[@]}" "$package" "$target:/tmp/moccd-flash/$name"
remote "$sudo_cmd mkdir -p /var/cache/moccd && cd /var/cache/moccd && \
        if [ -f moccd-trackd_current.deb ]; then $sudo_cmd mv moccd-trackd_current.deb moccd-trackd_previous.deb; fi && \
        $sudo_cmd cp /tmp/moccd-flash/$name moccd-trackd_current.deb && rm -rf /tmp/moccd-flash && \
        $sudo_cmd dpkg -i moccd-trackd_current.deb"
# Type=notify: restart returns when the daemon sent READY=1, or fails after TimeoutStartSec.
if remote "$sudo_cmd systemctl restart moccd-trackd.service && systemctl is-active --quiet moccd-trackd.service"; then
  remote "systemctl show -p StatusText --value moccd-trackd.service" || true
  echo "flash: moccd-trackd is running on $target"
else
  echo "flash: moccd-trackd did not report ready on $target; its log:" >&2
  remote "journalctl -u moccd-trackd.service -n 30 --no-pager" >&2 || true
  exit 1
fi
