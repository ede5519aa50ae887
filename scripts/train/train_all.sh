#!/bin/bash
# Reproduces plugins/dsp/model/onset_net.txt (live: the plugin's model, 3 frames of look-ahead and
# the rise picker)
# or onset_net_offline.txt (offline: vdrum-transcribe's, 24 frames, 70 ms, of look-ahead and a
# longer reach) from the repository and Debian packages.
# or plugins/dsp/model/metal_namer.txt (namer: vdrum-transcribe's metal namer, about 15 minutes on 2
# cores: 8 to render its 600 kits, 3 for their features, 4 to train).
# or plugins/dsp/model/note_verifier.txt (verifier: vdrum-transcribe's note verifier, after the namer:
# its 600 kits and 300 more with hand percussion, and the dev songs' accompaniments alone, the
# transcriber over all of them, then training; 21 minutes on 2 cores once the namer's kits are rendered).
# usage: scripts/train/train_all.sh [BUILD_DIR] [WORK_DIR] [live|offline|namer|verifier]   (from the repository root)
# Needs: python3-torch python3-scipy python3-numpy python3-soundfile python3-mido python3-mir-eval
#        fluidsynth fluid-soundfont-gm timgm6mb-soundfont hydrogen-drumkits openttd-openmsx
# About 85 minutes on 2 cores (36 min rendering, 5 min features, 36 min for the two networks at
# 9000 steps a run, 8 min to ship; measured 2026-12-18 to 2026-12-22), 16 GB of memory, 25 GB
# of disk, for the live variant; the offline one about 40 min more (the version-2 features, 12 min
# on 2 cores and 10 GB more of disk, then its eight runs, two at a time, about 26 min, and up to
# 13 min to ship, the val kits' version-2 features included; 2 min once they are cached).
# Only the dev-split kits and songs are used.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$ROOT/build}
WORK=${2:-$HOME/.cache}
T=$ROOT/scripts/train
VARIANT=${3:-live}
# MEMBERS: the networks of the model, each FEATURES:SEED (the front end's feature version and a
# training seed); several make an ensemble whose activations are averaged. Version 2 adds the
# long window's bands, which lag the onset by more than a live insert may wait. A version-1
# network reads version 2's first bands, which are its own, so the two versions mix in one model
# (model.on_common_features). OFFLINE_MEMBERS="2:1 2:2 2:3" trains three version-2 networks,
# LIVE_MEMBERS="1:2" one live network (the live model is two seeds averaged since 2026-12-18:
# the seed lottery in scripts/train/README.md).
# RECIPE_ARGS: the shipped recipe's train.py options (empty: the recipe before 2026-12-24);
# TRAIN_ARGS: more train.py options for every run (a candidate recipe); RUN_TAG: another name
# for the runs' files in WORK_DIR, so a candidate's networks do not overwrite the shipped recipe's;
# LIVE_AUG_SETS: the live variant's augmented sets in WORK_DIR (a candidate's; rendered beforehand);
# SHIP_ONLY=1: no rendering nor training, ship the runs already in WORK_DIR; SHIP_ARGS: more
# ship.py options; NOISE_BURSTS: bursts of each level in ship.py's steady noise, and in
# quiet_gates.py's for the offline variant (10 by default; the live one's quiet_gates.py takes 40).
PY=/usr/bin/python3
if [ "$VARIANT" = namer ]; then  # scripts/train/README.md, "The metal namer"
  cmake --build "$BUILD" --target vdrum-dsp-features -j2
  nice $PY "$T/render_kits.py" "$WORK/vd-met1" --first 8000 --kits 300 --fills --seed 61 --wide --rides &
  RIDES=$!
  nice $PY "$T/render_kits.py" "$WORK/vd-met2" --first 9000 --kits 300 --fills --seed 67 --wide --wide-metals
  wait $RIDES
  $PY "$T/train_metal_namer.py" "$ROOT/plugins/dsp/model/metal_namer.txt" --corpus "$WORK/vd-met1" --corpus "$WORK/vd-met2" \
    --tool "$BUILD/bin/vdrum-dsp-features" --cache "$WORK/vdrum-features"
  $PY "$T/train_metal_namer.py" --example "$ROOT/tests/plugin/data"  # a small random namer: the C++ against Python
  exit 0
fi
if [ "$VARIANT" = verifier ]; then  # scripts/train/README.md, "The note verifier"; the namer's sets first
  cmake --build "$BUILD" --target vdrum-dsp-features vdrum-transcribe -j2
  for d in vd-met1 vd-met2; do
    [ -f "$WORK/$d/kits.json" ] || { echo "train_all.sh verifier: $WORK/$d missing: run the namer variant first" >&2; exit 2; }
  done
  # Kits with hand percussion (render_kits.py --hand-percussion), two ranges at once.
  nice $PY "$T/render_kits.py" "$WORK/vd-met3" --first 10000 --kits 150 --fills --seed 71 --wide --wide-metals --rides --hand-percussion &
  FIRST=$!
  nice $PY "$T/render_kits.py" "$WORK/vd-met3b" --first 10150 --kits 150 --fills --seed 71 --wide --wide-metals --rides --hand-percussion
  wait $FIRST
  # Every note the transcriber writes on the dev songs' accompaniments alone is false (since 2026-12-25).
  nice $PY "$T/render_accompaniment.py" "$WORK/vd-accneg"
  # The transcriber's notes are cached under a digest of the models it runs with its verifier off,
  # so notes of a model trained since are never reused.
  BUNDLE="$BUILD/lv2/percussion-detect.lv2"
  NOTES=verifier_notes-$(for f in onset_net onset_net_offline onset_net_confirm metal_namer; do
    [ ! -f "$BUNDLE/$f.txt" ] || cat "$BUNDLE/$f.txt"; done | sha1sum | cut -c1-12)
  $PY "$T/train_note_verifier.py" "$ROOT/plugins/dsp/model/note_verifier.txt" --transcriber "$BUILD/bin/vdrum-transcribe" \
    --tool "$BUILD/bin/vdrum-dsp-features" --cache "$WORK/vdrum-features" \
    --corpus "$WORK/vd-met1" --corpus "$WORK/vd-met2" --corpus "$WORK/vd-met3" --corpus "$WORK/vd-met3b" \
    --negatives "$WORK/vd-accneg" --negatives-repeat 4 --notes "$NOTES"
  exit 0
fi
case "$VARIANT" in
  live) NET="--lookahead 3" PICKER=rise MODEL=onset_net.txt EXAMPLE=net_example.txt TAG=${RUN_TAG:-vd-live} MEMBERS=${LIVE_MEMBERS:-"1:1 1:2"}
        STEPS=9000  # since 2026-12-21 (3000 before): the augmented kits' frames drawn 0.6 times each, not 0.2
        SHIP="--max-latency 512 --val-kits $WORK/vd-val --val-kits $WORK/vd-val2"  # the issue's live budget at 44.1 kHz; kits no network heard
        # Since 2026-12-24 the kick's gate reads the low-passed peak, quiet in 40 bursts of each level.
        QUIET="--kick-lowpass-ms 30" QUIET_BURSTS=40
        AUG_SETS=${LIVE_AUG_SETS:-"vd-aug vd-aug2 vd-aug3 vd-aug4"} AUG_SHARE=0.4  # 0.4 since 2026-12-22 (0.25 before)
        # Since 2026-12-25 the dev songs' accompaniments alone, where no drum is struck, a tenth of the crops.
        NEGATIVES="--negatives $WORK/vd-accneg --negatives-share 0.1 --negatives-weight 8" ;;
  offline) NET="--lookahead 24 --arch 48x5x1,48x3x2,48x3x4,48x3x8,48x3x16" PICKER=peak
           MODEL=onset_net_offline.txt EXAMPLE=net_example_offline.txt TAG=${RUN_TAG:-vd-offline} MEMBERS=${OFFLINE_MEMBERS:-"2:1 1:1"}
           AUG_SETS="vd-aug vd-aug2 vd-aug3 vd-aug4" AUG_SHARE=0.25 STEPS=3000  # vd-aug4 since 2026-12-21: unseen hi-hats
           # The toms' threshold and gate from the val kits' tom fills as well (2026-12-22); the other groups' from the folds.
           SHIP="--val-kits $WORK/vd-val --val-kits $WORK/vd-val2 --val-kits-for TT --transcribe $BUILD/bin/vdrum-transcribe"
           QUIET="" QUIET_BURSTS=${NOISE_BURSTS:-10} NEGATIVES="" ;;
  *) echo "train_all.sh: unknown variant '$VARIANT' (live, offline, namer or verifier)" >&2; exit 2 ;;
esac
cmake --build "$BUILD" --target vdrum-dsp-features vdrum-transcribe -j2
TOOL=$BUILD/bin/vdrum-dsp-features
VERSIONS=$(for M in $MEMBERS; do echo "${M%%:*}"; done | sort -u)
if [ -z "${SHIP_ONLY:-}" ]; then
nice $PY "$T/render_corpus.py" "$WORK/vd-corpus" "$T/dev-split.json"
nice $PY "$T/render_patterns.py" "$WORK/vd-patterns" --per-kit 6
# Many new kits made from the dev kits' samples and a synthesiser (render_kits.py). The
# first and third sets never use ColomboAcousticDrumkit, so its fold sees a kit it never heard.
# The fourth (--wide) has snares and toms further from the dev kits' (synthesised membranes,
# dev pieces layered with them, re-pitched more): the live model needs it for unseen snares.
for d in vd-aug vd-aug2 vd-aug3 vd-aug4; do mkdir -p "$WORK/$d"; cp -n "$WORK"/vd-patterns/acc_*.npy "$WORK/$d/"; done
nice $PY "$T/render_kits.py" "$WORK/vd-aug" --kits 240 --exclude ColomboAcousticDrumkit --no-noise
nice $PY "$T/render_kits.py" "$WORK/vd-aug2" --first 240 --kits 120
nice $PY "$T/render_kits.py" "$WORK/vd-aug3" --first 400 --kits 200 --exclude ColomboAcousticDrumkit --fills --seed 13
nice $PY "$T/render_kits.py" "$WORK/vd-aug4" --first 600 --kits 300 --fills --seed 17 --wide
# Kits of the fourth set's kind that no network trains on: ship.py chooses the live model's
# thresholds on them too (scripts/train/README.md, "Thresholds also from kits no network heard"),
# and the offline model's tom threshold and gate.
nice $PY "$T/render_kits.py" "$WORK/vd-val" --first 2000 --kits 60 --fills --seed 41 --wide
nice $PY "$T/render_kits.py" "$WORK/vd-val2" --first 3000 --kits 60 --fills --seed 43 --wide
# Steady noise in which no drum is struck (RECIPE_ARGS' --noise).
nice $PY "$T/render_noise.py" "$WORK/vd-noise"
# The dev songs' accompaniments alone (the live variant's NEGATIVES).
nice $PY "$T/render_accompaniment.py" "$WORK/vd-accneg"
AUG="$(for d in $AUG_SETS; do echo -n " --aug $WORK/$d"; done) --aug-share $AUG_SHARE"
# Warm the feature cache once per version, so the parallel runs below only read it.
for F in $VERSIONS; do
  nice $PY -c "import sys, json; sys.path.insert(0, '$T'); import dataset, load_corpus; dataset.FEATURE_VERSION = $F; k = json.load(open('$T/dev-split.json'))['kits']; \
load_corpus.load('$WORK/vd-corpus', k, '$TOOL', '$WORK/vd-feat'); load_corpus.load('$WORK/vd-patterns', k, '$TOOL', '$WORK/vd-feat'); \
[load_corpus.load('$WORK/' + d, load_corpus.augmented_kits('$WORK/' + d), '$TOOL', '$WORK/vd-feat') for d in '$AUG_SETS'.split()]"
done
# Both shipped models since 2026-12-24: the crops pitch-shifted above 150 Hz, and steady noise.
RECIPE_ARGS=${RECIPE_ARGS-"--pitch-semitones 3 --pitch-above-hz 150 --noise $WORK/vd-noise --noise-share 0.05"}
COMMON="$NET --picker $PICKER --corpus $WORK/vd-corpus --extra $WORK/vd-patterns $AUG --tool $TOOL --cache $WORK/vd-feat --steps $STEPS --threads 1 --rare-boost 0.5 --eq-db 10 $RECIPE_ARGS $NEGATIVES ${TRAIN_ARGS:-}"
# Three leave-one-kit-out folds (a soundfont and two sampled kits) choose thresholds and
# timing; each fold leaves out every augmented kit made with its kit. The final network
# trains on all of it. Two at a time: each run holds about 8 GB of features. RUNS_AT_ONCE=1
# runs them one after the other, where two runs' features do not fit in memory (the same runs:
# each is single-threaded and seeded).
# A member's files: $WORK/$TAG-v$F-{fold-KIT,final}-s$S.txt(.pt).
train_run() { nice $PY "$T/train.py" "$@" & if [ "${RUNS_AT_ONCE:-2}" = 1 ]; then wait $!; fi; }
for M in $MEMBERS; do
  F=${M%%:*} S=${M#*:}
  RUN="$WORK/$TAG-v$F"
  train_run $COMMON --feature-version $F --seed $S --val-kit ColomboAcousticDrumkit --out "$RUN-fold-ColomboAcousticDrumkit-s$S.txt"
  train_run $COMMON --feature-version $F --seed $S --val-kit TimGM6mb --out "$RUN-fold-TimGM6mb-s$S.txt"
  wait
  train_run $COMMON --feature-version $F --seed $S --val-kit Audiophob --out "$RUN-fold-Audiophob-s$S.txt"
  train_run $COMMON --feature-version $F --seed $S --out "$RUN-final-s$S.txt"
  wait
done
fi
nets() {  # NAME: the members' networks, comma-separated (ship.py's ensemble)
  local out="" M
  for M in $MEMBERS; do out="$out${out:+,}$WORK/$TAG-v${M%%:*}-$1-s${M#*:}.txt.pt"; done
  echo "$out"
}
NOISE="--noise-bursts ${NOISE_BURSTS:-10}"
$PY "$T/ship.py" "$(nets final)" "$ROOT/plugins/dsp/model/$MODEL" --picker $PICKER $SHIP $NOISE ${SHIP_ARGS:-} --corpus "$WORK/vd-corpus" --tool "$TOOL" --cache "$WORK/vd-feat" \
  "$(nets fold-ColomboAcousticDrumkit):ColomboAcousticDrumkit" "$(nets fold-TimGM6mb):TimGM6mb" "$(nets fold-Audiophob):Audiophob"
# Rise gates raised where vdrum-transcribe itself (the C++ picker, not ship.py's) names a hit in
# ship.py's steady noise; on 2026-12-21 it changed neither shipped model.
$PY "$T/quiet_gates.py" "$ROOT/plugins/dsp/model/$MODEL" --transcribe "$BUILD/bin/vdrum-transcribe" --noise-bursts $QUIET_BURSTS $QUIET
# Which class of its group a hit is named, weighed on kits no network heard (README, "class weights").
$PY "$T/tune_class_weights.py" "$ROOT/plugins/dsp/model/$MODEL" "$WORK/vd-val" --transcribe "$BUILD/bin/vdrum-transcribe" \
  --write "$ROOT/plugins/dsp/model/$MODEL"
$TOOL --feature-version "$(echo "$VERSIONS" | tail -n 1)" "$T/../../tests/dsp/data/pattern_colombo.flac" "$WORK/vd-example.f32"
(cd "$T" && $PY make_net_example.py "$(nets final)" "$WORK/vd-example.f32" "$ROOT/tests/dsp/data/$EXAMPLE")
echo "wrote plugins/dsp/model/$MODEL and tests/dsp/data/$EXAMPLE"
