#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (-DPENUMBRA_SANITIZE=ON, in build-asan/; docs/sanitizers.md).
#   scripts/test-sanitized.sh                the suite only
#   scripts/test-sanitized.sh --fuzz [S]     then every fuzz target for S seconds (default 30)
#                                            from its committed corpus (clang: install-deps.sh --fuzz)
# PENUMBRA_JOBS sets the build's and CTest's parallelism (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=0
case "${1:-}" in
  "") ;;
  --fuzz) fuzz_seconds=${2:-30} ;;
  *) echo "usage: $0 [--fuzz [SECONDS]]" >&2; exit 2 ;;
esac
if [ "$fuzz_seconds" -gt 0 ] && ! command -v clang++-14 >/dev/null; then
  echo "test-sanitized: --fuzz needs clang++-14 (scripts/install-deps.sh --fuzz)" >&2
  exit 2
fi
jobs=${PENUMBRA_JOBS:-$(nproc)}
# Every report fails its test: ASan and UBSan abort (-fno-sanitize-recover=undefined), and
# LeakSanitizer's report at exit makes the exit status non-zero.
export ASAN_OPTIONS=${ASAN_OPTIONS:-strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
TIMEFORMAT="test-sanitized: %R s wall"
time {
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPENUMBRA_VIEWER=ON -DPENUMBRA_SANITIZE=ON
  cmake --build build-asan -j "$jobs"
  ctest --test-dir build-asan --output-on-failure -j "$jobs"
}
if [ "$fuzz_seconds" -gt 0 ]; then
  time {
    cmake -S . -B build-fuzz -DPENUMBRA_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 -DPENUMBRA_BUILD_TESTS=OFF
    cmake --build build-fuzz -j "$jobs" --target fuzz
    fuzz/run.sh "$fuzz_seconds"
  }
fi
