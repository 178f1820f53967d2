#!/usr/bin/env bash
# Builds penumbra and runs the whole test suite through CTest. The viewer is required
# (PENUMBRA_VIEWER=ON): its tests run headless under Xvfb (scripts/install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPENUMBRA_VIEWER=ON
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)"
