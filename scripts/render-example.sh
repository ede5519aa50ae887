#!/usr/bin/env bash
# Renders the built-in example (examples/groove.*.mid) to audio with fluidsynth and the
# FluidR3 General MIDI soundfont: OUT/groove.drums.wav and OUT/groove.mix.wav.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build/example}"
sf2=/usr/share/sounds/sf2/FluidR3_GM.sf2
mkdir -p "$out"
for part in drums mix; do
  wav="$out/groove.$part.wav"
  if [ ! -s "$wav" ] || [ "$root/examples/groove.$part.mid" -nt "$wav" ]; then
    fluidsynth -ni -q -g 0.5 -r 44100 -F "$wav.part.wav" "$sf2" "$root/examples/groove.$part.mid" >/dev/null 2>&1
    mv "$wav.part.wav" "$wav"
  fi
done
echo "$out/groove.drums.wav $out/groove.mix.wav"
