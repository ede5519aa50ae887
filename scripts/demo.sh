#!/usr/bin/env bash
# The main job on the built-in example: renders the example groove (drums with bass,
# piano and pad) to audio, then `vdrum-visualizer video` transcribes the full mix to a
# Standard MIDI File with vdrum-transcribe and renders the drummer playing it, with the
# audio, to build/example/groove.mp4. Last, the transcription is scored against the
# groove's own drum part.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
read -r drums mix < <(scripts/render-example.sh build/example)
build/bin/vdrum-visualizer video "$mix" -o build/example/groove.mp4
echo "wrote build/example/groove.mp4"
out=build/example/groove.mix.transcribed.mid
build/bin/vdrum-transcribe "$mix" -o "$out" --preset full_mix -q
echo "transcription of the full mix against the groove's drum part (the five classes, then each detected sound):"
build/bin/vdrum-transcribe --score examples/groove.drums.mid "$out" --by-sound
