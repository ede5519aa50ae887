#!/usr/bin/python3
"""The class weights of a model file (its optional `class_weights` line): which class of a group
a hit is named (closed, open or pedal hi-hat; high, mid or floor tom; crash or ride).

usage: tune_class_weights.py MODEL.txt VAL_KITS_DIR [--transcribe build/bin/vdrum-transcribe]
                             [--values 0.5,0.7,1,1.4,2,2.8] [--passes 1] [--work DIR] [--write OUT.txt]
The detector names a group's hit after the class whose activation times its weight is largest.
On a render_kits.py corpus of kits no network heard, `vdrum-transcribe --model` runs the model
with each candidate weight over every clip (drums alone and mixes), scored per detected sound
(`--score-pairs --by-sound --json`, against the notes each clip's kit sounds). Coordinate search:
each group's classes after its first (whose weight stays 1), one at a time, keeps the value with
the best mean F of the group's sounds; ties keep the weight nearest 1. It starts from the model
file's own weights (1 where it has none); --passes 0 only scores them. Prints every run and the
weights found; --write writes the model file with them.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dataset  # noqa: E402
import export_model  # noqa: E402
from tune_song_pass import ROOT, sounding_notes, val_clips  # noqa: E402

SOUNDS = dataset.CLASSES  # the scorer's detected sounds are the model's classes, by name


def with_weights(model_text, weights):
    """The model text with its class_weights line."""
    lines = export_model.with_optional_line(model_text.split("\n"), "class_weights", " ".join(f"{w:g}" for w in weights))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model")
    ap.add_argument("val_kits")
    ap.add_argument("--transcribe", default=os.path.join(ROOT, "build/bin/vdrum-transcribe"))
    ap.add_argument("--values", default="0.5,0.7,1,1.4,2,2.8")
    ap.add_argument("--passes", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", default=None)
    ap.add_argument("--write", default=None)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="vd-class-weights-")
    os.makedirs(work, exist_ok=True)
    text = open(a.model).read()
    clips = list(val_clips(a.val_kits))
    truth_dir = os.path.join(work, "truth")
    os.makedirs(truth_dir, exist_ok=True)
    truths = {}
    for kit, clip, _, ref, _ in clips:
        out = os.path.join(truth_dir, f"{kit}.{clip}.tsv")
        if out not in truths.values():
            playable = sounding_notes(ref)
            with open(out, "w") as f:
                f.writelines(l for l in open(ref) if l.strip() and int(l.split("\t")[1]) in playable)
        truths[(kit, clip)] = out

    cache = {}

    def score(weights):
        key = tuple(weights)
        if key in cache:
            return cache[key]
        run = os.path.join(work, "w_" + "_".join(f"{w:g}" for w in weights))
        os.makedirs(run, exist_ok=True)
        model = os.path.join(run, "model.txt")
        open(model, "w").write(with_weights(text, weights))
        pairs = os.path.join(run, "pairs.txt")
        cmds, lines = [], []
        for kit, clip, part, _, audio in clips:
            est = os.path.join(run, f"{kit}.{clip}.{part}.tsv")
            if not os.path.exists(est):
                cmds.append([a.transcribe, audio, "--tsv", "-q", "--model", model, "-o", est])
            lines.append(f"{truths[(kit, clip)]}\t{est}\n")
        open(pairs, "w").writelines(lines)
        procs = []
        for cmd in cmds:  # a.jobs at a time
            procs.append(subprocess.Popen(cmd))
            if len(procs) >= a.jobs:
                if procs.pop(0).wait():
                    sys.exit("tune_class_weights: vdrum-transcribe failed")
        for p in procs:
            if p.wait():
                sys.exit("tune_class_weights: vdrum-transcribe failed")
        s = json.loads(subprocess.run([a.transcribe, "--score-pairs", pairs, "--json"], check=True,
                                      capture_output=True, text=True).stdout)
        cache[key] = s
        return s

    def group_f(s, g):
        return sum(s["sounds"][SOUNDS[c]]["f"] for c in dataset.GROUPS[g]) / len(dataset.GROUPS[g])

    def show(weights, s):
        print(" ".join(f"{w:g}" for w in weights), "| F3 %.4f F5 %.4f |" % (s["f3"], s["f5"]),
              " ".join(f"{n} {s['sounds'][n]['f']:.3f}" for n in SOUNDS[2:]), flush=True)

    own = [l.split()[1:] for l in text.split("\n") if l.startswith("class_weights ")]
    weights = [float(w) for w in own[0]] if own else [1.0] * len(SOUNDS)
    values = [float(v) for v in a.values.split(",")]
    base = score(weights)
    show(weights, base)
    for _ in range(a.passes):
        for g, members in enumerate(dataset.GROUPS):
            for c in members[1:]:
                best, best_f = weights[c], group_f(score(weights), g)
                for v in values:
                    trial = list(weights)
                    trial[c] = v
                    s = score(trial)
                    show(trial, s)
                    f = group_f(s, g)
                    if f > best_f + 1e-9 or (abs(f - best_f) <= 1e-9 and abs(v - 1) < abs(best - 1)):
                        best, best_f = v, f
                weights[c] = best
    final = score(weights)
    print("weights:", " ".join(f"{w:g}" for w in weights))
    show(weights, final)
    if a.write:
        open(a.write, "w").write(with_weights(text, weights))


if __name__ == "__main__":
    main()
