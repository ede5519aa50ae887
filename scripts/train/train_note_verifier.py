#!/usr/bin/python3
"""Train the note verifier: did a hit of the note's drum sound where vdrum-transcribe wrote it?

The detector's false notes are of a few kinds: a bass or piano note taken for a tom on a mix, a
conga or a tambourine taken for a drum, the ring of a cymbal taken for a hi-hat, a snare's echo.
A network trained on the transcriber's own notes learns them: vdrum-transcribe (its default, the
verifier off) transcribes every clip of the corpora, and each note it wrote is an example: the
metal namer's input around it (train_metal_namer.pooled: 8 bins of 48 bands, -23 to +280 ms) and
five targets, one per group (kick, snare, hi-hat, tom, cymbal), 1 where the truth holds a hit of
that group the kit sounds within 50 ms. Five sigmoids; vdrum-transcribe drops a note whose group's
is below plugins/transcribe/note_verifier.hpp's threshold. The file is a hit network's
(plugins/dsp/model/README.md) whose first word is vdrum-note-verifier.

usage: train_note_verifier.py OUT.txt --corpus DIR [--corpus DIR ...] [--transcriber build/bin/vdrum-transcribe]
                              [--tool build/bin/vdrum-dsp-features] [--cache DIR] [--steps N] [--hidden N] [--seed S]
                              [--live] [--exclude-source DEV_KIT] [--examples-only] [--negatives DIR [--negatives-repeat N]]
                              [--notes NAME]
Each corpus is a render_kits.py corpus (kits made from the dev kits only). The transcriber's notes
are kept in CORPUS/verifier_notes/ (delete them when the transcriber changes, or give a candidate
transcriber's notes another NAME; train_all.sh names them after a digest of the models).
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dataset  # noqa: E402
import train_metal_namer as namer  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
GROUP_OF_CLASS = {c: g for g, members in enumerate(dataset.GROUPS) for c in members}
WINDOW_S = 0.05  # the scorer's
# --live: the plugin's Live notes, judged when they are decided. The detector has then heard 3
# frames after the onset's, and keeps 60 before it (percussion_detector.cpp's kHistory). Measured,
# not shipped (scripts/train/README.md, "The live verifier"; the detector's side is on the branch
# live-verifier).
LIVE_BINS = [(-48, -24), (-24, -12), (-12, -6), (-6, -3), (-3, -1), (-1, 0), (0, 1), (1, 2), (2, 3), (3, 4)]


def transcribed(transcriber, audio, out, live=False):
    """[(time_s, group)] of the notes the transcriber (verifier off) writes for audio, cached in out."""
    if not os.path.exists(out):
        part = f"{out}.{os.getpid()}.part"
        mode = ["--live"] if live else ["--note-verifier", "off"]
        subprocess.run([transcriber, audio, "--tsv", "-q", *mode, "-o", part], check=True)
        os.replace(part, out)
    notes = []
    for line in open(out):
        p = line.split("\t")
        if len(p) >= 2 and int(p[1]) in dataset.NOTE_CLASS:
            notes.append((float(p[0]), GROUP_OF_CLASS[dataset.NOTE_CLASS[int(p[1])]]))
    return notes


def clip_examples(clip, transcriber, tool, cache, live=False, notes_name=None):
    kit, tsv, audio, part, playable = clip
    notes_dir = os.path.join(os.path.dirname(os.path.dirname(tsv)), notes_name or ("live_verifier_notes" if live else "verifier_notes"))
    os.makedirs(notes_dir, exist_ok=True)
    name = f"{kit}.{os.path.basename(tsv)[:-4]}.{part}.tsv"
    notes = transcribed(transcriber, audio, os.path.join(notes_dir, name), live)
    if not notes:
        return [], []
    truth = [np.array([t for t, c, _ in dataset.onsets(tsv, playable) if GROUP_OF_CLASS[c] == g]) for g in range(5)]
    feats = dataset.features(tool, audio, cache)
    xs, ys = [], []
    for t, _ in notes:
        xs.append(namer.pooled(feats, namer.frame_of(t), LIVE_BINS if live else None))
        ys.append([float(len(r) > 0 and np.min(np.abs(r - t)) <= WINDOW_S) for r in truth])
    return xs, ys


def kit_sources(corpus):
    """{kit: the set of dev kits (or "synth") its pieces were taken from}, from the corpus's recipes."""
    recipes = json.load(open(os.path.join(corpus, "kits.json")))
    return {k: {v["source"] for v in r.values() if isinstance(v, dict) and "source" in v} for k, r in recipes.items()}


def load_examples(corpora, transcriber, tool, cache, live=False, exclude_source=None, notes_name=None):
    clips = []
    for corpus in corpora:
        sources = kit_sources(corpus)
        clips += [c for c in namer.corpus_clips(corpus) if exclude_source not in sources[c[0]]]
    xs, ys = [], []
    # Two at a time (the transcriber, then the features); the examples in the clips' order.
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        for x, y in pool.map(lambda c: clip_examples(c, transcriber, tool, cache, live, notes_name), clips):
            xs += x
            ys += y
    return np.array(xs, np.float32), np.array(ys, np.float32)


def negative_examples(negatives_dir, transcriber, tool, cache, notes_name=None):
    """Every note the transcriber writes for render_accompaniment.py's files, where no drum is struck:
    all five targets 0. The notes are kept in negatives_dir/verifier_notes/ (or notes_name)."""
    notes_dir = os.path.join(negatives_dir, notes_name or "verifier_notes")
    os.makedirs(notes_dir, exist_ok=True)
    xs = []
    for name in sorted(os.listdir(negatives_dir)):
        if not name.endswith(".flac"):
            continue
        audio = os.path.join(negatives_dir, name)
        notes = transcribed(transcriber, audio, os.path.join(notes_dir, name[:-5] + ".tsv"))
        feats = dataset.features(tool, audio, cache) if notes else None
        xs += [namer.pooled(feats, namer.frame_of(t)) for t, _ in notes]
    return np.array(xs, np.float32).reshape(len(xs), -1), np.zeros((len(xs), 5), np.float32)


def train(a):
    x, y = load_examples(a.corpus, a.transcriber, a.tool, a.cache, a.live, a.exclude_source, a.notes)
    if a.negatives:
        nx, ny = negative_examples(a.negatives, a.transcriber, a.tool, a.cache, a.notes)
        print(f"{len(nx)} notes of the accompaniments alone, each {a.negatives_repeat} times", flush=True)
        x, y = np.concatenate([x] + [nx] * a.negatives_repeat), np.concatenate([y] + [ny] * a.negatives_repeat)
    print(f"{len(x)} notes; the share of them where each group (KD SD HH TT CY) sounds:", np.round(y.mean(0), 3), flush=True)
    if a.examples_only:
        return
    namer.write_model(a.out, *namer.fit(x, y, a.hidden, a.steps, a.seed), outputs_word="groups",
                      magic="vdrum-live-verifier" if a.live else "vdrum-note-verifier", bins=LIVE_BINS if a.live else None)
    print("wrote", a.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--corpus", action="append", required=True)
    ap.add_argument("--transcriber", default=os.path.join(ROOT, "build/bin/vdrum-transcribe"))
    ap.add_argument("--tool", default=os.path.join(ROOT, "build/bin/vdrum-dsp-features"))
    ap.add_argument("--cache", default=os.path.expanduser("~/.cache/vdrum-features"))
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--hidden", type=int, default=128)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--live", action="store_true", help="the live verifier: the plugin's Live notes, heard as they are decided")
    ap.add_argument("--examples-only", action="store_true", help="transcribe and cache, train nothing")
    ap.add_argument("--notes", metavar="NAME", help="each corpus's subdirectory for the transcriber's notes "
                    "(verifier_notes, live_verifier_notes with --live): another for a candidate transcriber")
    ap.add_argument("--negatives", metavar="DIR",
                    help="render_accompaniment.py's files: every note the transcriber writes there is false (not with --live)")
    ap.add_argument("--negatives-repeat", type=int, default=1, help="each --negatives note counts this many times")
    ap.add_argument("--exclude-source", metavar="DEV_KIT",
                    help="learn only from the kits with no piece of this dev kit: its own songs (render_corpus.py --only DEV_KIT) "
                         "are then a kit the verifier never heard")
    a = ap.parse_args()
    if a.negatives and a.live:
        ap.error("--negatives are the offline transcriber's notes, not Live's")
    dataset.FEATURE_VERSION = 1
    train(a)


if __name__ == "__main__":
    main()
