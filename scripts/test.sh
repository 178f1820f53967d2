#!/usr/bin/env bash
# Builds penumbra and runs the whole test suite through CTest. The viewer and the Python
# package are required (PENUMBRA_VIEWER=ON, PENUMBRA_PYTHON=ON): the viewer's tests run
# headless under Xvfb, the Python tests as Python.* (scripts/install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPENUMBRA_VIEWER=ON -DPENUMBRA_PYTHON=ON
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)"
