#!/usr/bin/env bash
# Runs fuzz targets one after another (docs/fuzzing.md):  fuzz/run.sh SECONDS [TARGET...]
# Each starts from its committed seeds (fuzz/corpus/<target>, read only) and keeps what it
# finds in build-fuzz/corpus/<target>; crashes, leaks and timeouts go to build-fuzz/artifacts/.
# PENUMBRA_FUZZ_SEED fixes libFuzzer's seed (default: a new one each run); PENUMBRA_FUZZ_RSS_MB
# and PENUMBRA_FUZZ_TIMEOUT are its memory limit and per-input timeout (default 2048 MB, 10 s).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:?usage: fuzz/run.sh SECONDS [TARGET...]}
shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_gltf fuzz_glb fuzz_obj fuzz_json_scene fuzz_exr fuzz_png)
mkdir -p build-fuzz/artifacts
status=0
TIMEFORMAT="== %R s wall, %U s user + %S s system CPU"
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t"
  extra=()
  [ -f "fuzz/$t.dict" ] && extra=("-dict=fuzz/$t.dict")
  [ -n "${PENUMBRA_FUZZ_SEED:-}" ] && extra+=("-seed=$PENUMBRA_FUZZ_SEED")
  echo "== $t: ${seconds} s"
  # -close_fd_mask=2: the loaders' warnings go nowhere; libFuzzer and sanitizer reports stay.
  time build-fuzz/fuzz/"$t" -max_total_time="$seconds" -timeout="${PENUMBRA_FUZZ_TIMEOUT:-10}" -rss_limit_mb="${PENUMBRA_FUZZ_RSS_MB:-2048}" -close_fd_mask=2 \
    -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$t-" "${extra[@]}" \
    "build-fuzz/corpus/$t" "fuzz/corpus/$t" || status=1
done
exit $status
