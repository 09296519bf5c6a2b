#!/usr/bin/env bash
# Install the Debian 12 packages teanoise needs, if any is missing. Runs as root, or through
# sudo when available. Safe to run again: it does nothing when everything is there.
set -euo pipefail
# clang and its runtime libraries (libFuzzer) are for `make fuzz` only; groff-base renders the
# manual pages in make check; python3-venv and python3-dev are for `make check-python` (a venv,
# and Python.h for the extension); g++ (build-essential) builds the C++11 header check.
packages=(build-essential pkg-config libpng-dev libopenexr-dev check libfftw3-dev
          ocl-icd-opencl-dev opencl-headers pocl-opencl-icd libembree-dev dieharder python3
          groff-base clang libclang-rt-14-dev python3-venv python3-dev
          openmpi-bin libopenmpi-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
