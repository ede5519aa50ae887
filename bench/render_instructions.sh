#!/usr/bin/env bash
# Instructions executed per video frame (draw + read back at 1280x720), counted by valgrind
# (callgrind): unlike time on a shared VM, whose speed drifts by a factor of two, the count is
# the same from run to run, so two builds compare in one run each.
# Usage: bench/render_instructions.sh [BUILD_DIR] [ENV=VALUE...]    (needs valgrind; ~2 min)
# llvmpipe rasterises on the main thread (LP_NUM_THREADS=0) and compiles every shader afresh
# (no disk cache), so that only the frames differ between the two runs subtracted.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
shift $(( $# >= 1 ? 1 : 0 )) || true
bench="$build/bin/render_stage_bench"
count() {  # instructions of a run drawing 3 x $frames frames (and reading each back), and one more
  env MESA_SHADER_CACHE_DISABLE=true LP_NUM_THREADS=0 STAGE_ONLY="FXAA, Y" "$@" \
    valgrind --tool=callgrind --smc-check=all --callgrind-out-file=/dev/null "$bench" "" "$frames" 2>&1 |
    awk '/Collected/ {print $4}'
}
frames=0
a=$(count "$@")
frames=2
b=$(count "$@")
echo "$(( (b - a) / 6 / 1000000 )) M instructions per video frame (draw + read back)"
