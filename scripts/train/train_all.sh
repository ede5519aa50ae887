#!/bin/bash
# Reproduces plugins/dsp/model/onset_net.txt from the repository and Debian packages.
# usage: scripts/train/train_all.sh [BUILD_DIR] [WORK_DIR]   (from the repository root)
# Needs: python3-torch python3-numpy python3-soundfile python3-mido python3-mir-eval
#        fluidsynth fluid-soundfont-gm timgm6mb-soundfont hydrogen-drumkits openttd-openmsx
# About 35 min on 2 cores. Only the dev-split kits and songs are used.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$ROOT/build}
WORK=${2:-$HOME/.cache}
T=$ROOT/scripts/train
PY=/usr/bin/python3
cmake --build "$BUILD" --target vdrum-dsp-features -j2
TOOL=$BUILD/bin/vdrum-dsp-features
nice $PY "$T/render_corpus.py" "$WORK/vd-corpus" "$T/dev-split.json"
nice $PY "$T/render_patterns.py" "$WORK/vd-patterns" --per-kit 6
# Warm the feature cache once, so the parallel runs below only read it.
nice $PY -c "import sys, json; sys.path.insert(0, '$T'); import load_corpus; k = json.load(open('$T/dev-split.json'))['kits']; \
load_corpus.load('$WORK/vd-corpus', k, '$TOOL', '$WORK/vd-feat'); load_corpus.load('$WORK/vd-patterns', k, '$TOOL', '$WORK/vd-feat')"
COMMON="--corpus $WORK/vd-corpus --extra $WORK/vd-patterns --tool $TOOL --cache $WORK/vd-feat --steps 1500 --threads 1"
# Two leave-one-kit-out folds (a soundfont and a sampled kit) choose thresholds and timing;
# the final network trains on every dev kit at the same time.
for kit in TimGM6mb ColomboAcousticDrumkit; do
  nice $PY "$T/train.py" $COMMON --val-kit $kit --out "$WORK/vd-fold-$kit.txt" --report "$WORK/vd-fold-$kit.json" &
done
nice $PY "$T/train.py" $COMMON --out "$WORK/vd-final.txt" &
wait
$PY "$T/ship.py" "$WORK/vd-final.txt.pt" "$ROOT/plugins/dsp/model/onset_net.txt" \
  "$WORK/vd-fold-TimGM6mb.json" "$WORK/vd-fold-ColomboAcousticDrumkit.json"
$TOOL "$T/../../tests/dsp/data/pattern_colombo.flac" "$WORK/vd-example.f32"
(cd "$T" && $PY make_net_example.py "$WORK/vd-final.txt.pt" "$WORK/vd-example.f32" "$ROOT/tests/dsp/data/net_example.txt")
echo "wrote plugins/dsp/model/onset_net.txt and tests/dsp/data/net_example.txt"
