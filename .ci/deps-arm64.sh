#!/usr/bin/env bash
# Install what `make check-arm64` needs on Debian 12: the AArch64 cross compiler, qemu's user
# mode, and the arm64 builds of Check (multiarch). Safe to run again.
set -euo pipefail
need=()
command -v aarch64-linux-gnu-gcc >/dev/null || need+=(gcc-aarch64-linux-gnu libc6-dev-arm64-cross)
command -v qemu-aarch64 >/dev/null || need+=(qemu-user)
dpkg-query -W -f='${Status}' check:arm64 2>/dev/null | grep -q "install ok installed" ||
    need+=(check:arm64 libsubunit-dev:arm64)
if [ ${#need[@]} -eq 0 ]; then
  echo "deps-arm64: all present"
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "deps-arm64: need root (or sudo) to install: ${need[*]}" >&2; exit 1; }
  sudo=sudo
fi
echo "deps-arm64: installing ${need[*]}"
export DEBIAN_FRONTEND=noninteractive
dpkg --print-foreign-architectures | grep -qx arm64 || $sudo dpkg --add-architecture arm64
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${need[@]}"
