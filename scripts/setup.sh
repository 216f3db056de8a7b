#!/usr/bin/env bash
# Installs exactly what moccd needs on Debian 12, and nothing when it is already there.
# Usage: scripts/setup.sh            host build, tests, tools and the aarch64 cross build
set -euo pipefail

need_root() { if [ "$(id -u)" -ne 0 ]; then echo "sudo"; fi; }
SUDO=$(need_root)

# Host: compiler, build tools, libraries of the core and the tools, reference libraries of tests.
host_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev            # fixed-size matrices of the core
  libyaml-cpp-dev          # rig, sequence and configuration files (init only)
  libsodium-dev            # pose stream: HMAC-SHA256 authentication
  libcamera-dev            # libcamera capture backend (hal/libcamera)
  cpputest                 # unit tests
  python3                  # tests and scripts: the evaluation end-to-end test, results report
  libgsl-dev               # tests: GSL's Akima interpolation as the reference
  libopencv-dev            # tests: cv::projectPoints as the reference; renderer: reads photographs
  opencv-doc               # renderer: real photographs for cluttered backgrounds
  clang libclang-rt-dev    # fuzz preset: clang with libFuzzer and the sanitizer runtimes
)
# Cross build for the 64-bit ARM sensor head, with qemu to run its tests on this machine.
cross_packages=(g++-aarch64-linux-gnu qemu-user)
# Target libraries of the core and its tests, through Debian multiarch. libyaml-cpp-dev is not
# co-installable across architectures, so its arm64 headers and CMake files are unpacked into
# build/deps/aarch64 (see unpack_cross_dev below) and only its runtime is installed.
cross_target_packages=(libcpputest-dev:arm64 libyaml-cpp0.7:arm64 libsodium-dev:arm64)
cross_unpacked_packages=(libyaml-cpp-dev:arm64 libyaml-cpp0.7:arm64)
# libcamera (hal/libcamera) and the libraries it needs that no other arm64 package here installs.
# Unpacked, not installed: through multiarch the host's libgnutls30 would have to be upgraded to
# the arm64 package's version (Multi-Arch: same; the installed one may be gone from the archive),
# and libudev1 with systemd unless pinned.
cross_unpacked_packages+=(libcamera-dev:arm64 libcamera0.0.3:arm64 libdw1:arm64 libelf1:arm64
  libbz2-1.0:arm64 zlib1g:arm64 liblzma5:arm64 libzstd1:arm64 libgnutls30:arm64 libgmp10:arm64
  libhogweed6:arm64 libnettle8:arm64 libp11-kit0:arm64 libffi8:arm64 libtasn1-6:arm64
  libidn2-0:arm64 libunistring2:arm64 liblttng-ust1:arm64 liblttng-ust-common1:arm64
  liblttng-ust-ctl5:arm64 libnuma1:arm64 libudev1:arm64 libunwind8:arm64 libyaml-0-2:arm64)
deps_dir="$(cd "$(dirname "$0")/.." && pwd)/build/deps/aarch64"

unpack_cross_dev() {
  local marker="$deps_dir/.unpacked"
  if [ -f "$marker" ] && [ "$(cat "$marker")" = "${cross_unpacked_packages[*]}" ]; then return; fi
  echo "setup: unpacking ${cross_unpacked_packages[*]} into $deps_dir"
  local tmp
  tmp=$(mktemp -d)
  chmod 777 "$tmp"
  (cd "$tmp" && apt-get download "${cross_unpacked_packages[@]}" > /dev/null)
  rm -rf "$deps_dir"
  mkdir -p "$deps_dir"
  for deb in "$tmp"/*.deb; do dpkg-deb -x "$deb" "$deps_dir"; done
  rm -rf "$tmp"
  echo "${cross_unpacked_packages[*]}" > "$marker"
}

# libsystemd (daemon: readiness and watchdog) is Multi-Arch: same, so the arm64 and host packages
# must have one version. systemd itself depends on exactly its libsystemd0, so the development
# packages are pinned to the libsystemd0 already installed instead of upgrading systemd.
systemd_version=$(dpkg-query -W -f='${Version}' libsystemd0:amd64 2>/dev/null || true)
pin() { if [ -n "$systemd_version" ]; then echo "$1=$systemd_version"; else echo "$1"; fi; }
systemd_packages=("$(pin libsystemd-dev)" "$(pin libsystemd-dev:arm64)" "$(pin libsystemd0:arm64)")
# Packaging (CPack DEB runs dpkg-deb; `file` serves dpkg-shlibdeps) and the flash script (ssh, scp).
tool_packages=(dpkg-dev file openssh-client)

missing=()
for p in "${host_packages[@]}" "${cross_packages[@]}" "${cross_target_packages[@]}" \
         "${systemd_packages[@]}" "${tool_packages[@]}"; do
  dpkg-query -W -f='${Status}' "${p%%=*}" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: every package is installed"
else
  echo "setup: installing ${missing[*]}"
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    echo "setup: enabling the arm64 architecture for cross-build libraries (dpkg multiarch)"
    $SUDO dpkg --add-architecture arm64
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
unpack_cross_dev
echo "setup: done"
