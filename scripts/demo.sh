#!/usr/bin/env bash
# The main job on the built-in example: renders the example groove (drums with bass,
# piano and pad), transcribes the full mix to a Standard MIDI File with vdrum-transcribe
# and scores the result against the groove's own drum part.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
read -r drums mix < <(scripts/render-example.sh build/example)
out=build/example/groove.mix.transcribed.mid
build/bin/vdrum-transcribe "$mix" -o "$out" --preset full_mix
echo "wrote $out"
build/bin/vdrum-transcribe --score examples/groove.drums.mid "$out"
