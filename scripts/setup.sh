#!/usr/bin/env bash
# One command for a new machine: install the dependencies, build penumbra (Release),
# and render the bundled default scene (the Cornell box) to cornell.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
build/penumbra render scenes/cornell/cornell.gltf --spp 64 --output cornell.png
