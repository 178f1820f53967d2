#!/usr/bin/env bash
# One command for a new machine: install the dependencies, build penumbra (Release),
# and render the bundled default scene (the Cornell box) to cornell.png with the ratio
# estimator (16 accumulated frames).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
build/penumbra render scenes/cornell/cornell.gltf --method ratio --frames 16 --output cornell.png
