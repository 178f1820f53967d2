#!/usr/bin/env bash
# Installs everything penumbra needs to build and test, from Debian 12 packages only.
set -euo pipefail
packages=(
  build-essential cmake pkg-config python3
  libembree-dev libtbb-dev
  libtinygltf-dev libtinyobjloader-dev libstb-dev nlohmann-json3-dev
  libopenexr-dev libpng-dev
  libcli11-dev libgtest-dev libbenchmark-dev
  libhwy-dev  # Google Highway: SIMD kernels with runtime ISA dispatch (render/analytic_simd.cpp)
  chromium  # headless, for the test that opens penumbra study's report (tests/study)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
