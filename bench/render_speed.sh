#!/usr/bin/env bash
# Render + encode speed of `vdrum-visualizer render` at 1280x720, 30 fps, with the audio muxed.
# Usage: bench/render_speed.sh [BUILD_DIR] [SECONDS] [SAMPLES...]
# Prints, per MSAA setting: wall time, CPU time (user+sys of the visualizer, llvmpipe's threads
# and ffmpeg), the real-time factor on the wall clock, and the factor the CPU time allows on two
# idle cores (the figure to compare with the target of 2x on this 2-core machine when it is shared).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
seconds="${2:-20}"
shift $(( $# >= 2 ? 2 : $# )) || true
samples=("${@:-4}")
[ ${#samples[@]} -eq 0 ] && samples=(4)
exe="$build/bin/vdrum-visualizer"
read -r _ mix < <("$root/scripts/render-example.sh" "$build/example")
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores; $seconds s of examples/groove at 1280x720 30 fps"
for s in "${samples[@]}"; do
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$exe" render "$root/examples/groove.drums.mid" --audio "$mix" \
    -o "$out/v.mp4" --size 1280x720 --fps 30 --duration "$seconds" --samples "$s" -q
  read -r wall user sys < "$out/time"
  frames=$(ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=nb_read_frames -of csv=p=0 "$out/v.mp4")
  # The duration is what was rendered (the example may be shorter than asked for).
  awk -v s="$s" -v w="$wall" -v u="$user" -v y="$sys" -v f="$frames" -v c="$(nproc)" 'BEGIN {
    cpu = u + y; d = f / 30.0;
    printf "samples %d: %d frames, wall %.1f s (%.2fx real time), cpu %.1f s = %.1f ms/frame (%.2fx real time on %d idle cores)\n",
           s, f, w, d / w, cpu, 1000 * cpu / f, d / (cpu / c), c }'
done
