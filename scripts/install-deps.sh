#!/usr/bin/env bash
# Installs the Debian 12 packages fathom builds and tests with; does nothing when all are present.
# Run as root (or it prints the one apt-get line to run).
set -euo pipefail
packages=(
  build-essential cmake pkg-config clang
  zlib1g-dev libbz2-dev libpng-dev libjpeg62-turbo-dev libtiff-dev
  nlohmann-json3-dev libcli11-dev libtbb-dev libpugixml-dev libgdcm-dev libcpp-httplib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-scipy
)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]} == 0)); then exit 0; fi
echo "Installing: ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
    echo "Please run as root: apt-get install -y ${missing[*]}" >&2; exit 1
  fi
else SUDO=""; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q || true
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
