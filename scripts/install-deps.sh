#!/usr/bin/env bash
# Installs everything penumbra needs to build and test, from Debian 12 packages only.
#   scripts/install-deps.sh          the packages of the normal (gcc) build and its tests
#   scripts/install-deps.sh --fuzz   also clang and libFuzzer, for -DPENUMBRA_FUZZ=ON (docs/fuzzing.md)
set -euo pipefail
fuzz=0
for arg in "$@"; do
  case "$arg" in
    --fuzz) fuzz=1 ;;
    *) echo "usage: $0 [--fuzz]" >&2; exit 2 ;;
  esac
done
packages=(
  build-essential cmake pkg-config python3
  libembree-dev libtbb-dev
  libtinygltf-dev libtinyobjloader-dev libstb-dev nlohmann-json3-dev
  libopenexr-dev libpng-dev
  libcli11-dev libgtest-dev libbenchmark-dev
  libhwy-dev  # Google Highway: SIMD kernels with runtime ISA dispatch (render/analytic_simd.cpp)
  chromium  # headless, for the test that opens penumbra study's report (tests/study)
  # `penumbra view` (docs/viewer.md): GLFW, OpenGL and Dear ImGui (whose GLFW and OpenGL 3
  # backend sources in /usr/share/doc/libimgui-dev are compiled by CMake), and for its
  # headless tests an X server in memory with Mesa's software OpenGL (llvmpipe)
  libglfw3-dev libgl-dev libimgui-dev
  xvfb xauth libgl1-mesa-dri
  # The Python package (docs/python.md): pybind11 and Python's headers for the module,
  # NumPy for its arrays and tests
  pybind11-dev python3-dev python3-numpy
)
# Optional: the fuzz targets in fuzz/ (clang 14 with AddressSanitizer, UBSan and libFuzzer).
fuzz_packages=(clang libfuzzer-14-dev)
if [ "$fuzz" -eq 1 ]; then packages+=("${fuzz_packages[@]}"); fi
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
