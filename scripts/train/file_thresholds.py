#!/usr/bin/python3
"""Choose a model file's thresholds on kits no network heard, without its networks.

usage: file_thresholds.py MODEL.txt --transcribe build/bin/vdrum-transcribe --val-kits DIR
                          [--kits 30] [-o OUT.txt] [--jobs 2]
ship.py chooses thresholds on its networks' activations; a model whose networks are gone
(the offline model's) has only its file. Here vdrum-transcribe runs the file on a render_kits.py
corpus (drums alone with the drum-bus thresholds, mixes with the full-mix ones) once per
threshold of GRID, every group at that threshold; each group and mode keeps its best F (50 ms,
hits the kit cannot sound left out). Rise gates are left as they are: quiet_gates.py after.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import evaluate  # noqa: E402
import export_model  # noqa: E402
import kit_playable  # noqa: E402
import load_corpus  # noqa: E402

GRID = np.round(np.arange(0.15, 0.751, 0.05), 2)
MODES = {"drums": ("drum_bus", "thresholds_drum_bus"), "mix": ("full_mix", "thresholds_full_mix")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("--transcribe", required=True)
    ap.add_argument("--val-kits", required=True)
    ap.add_argument("--kits", type=int, default=30, help="the first this many kits of --val-kits")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("-o", "--out", help="default: rewrite MODEL")
    a = ap.parse_args()
    lines = open(a.model).read().split("\n")
    recipes = json.load(open(os.path.join(a.val_kits, "kits.json")))
    kits = load_corpus.augmented_kits(a.val_kits)[:a.kits]
    with tempfile.TemporaryDirectory() as tmp:
        # References without the hits the kit cannot sound, as ship.py's pools have them.
        files = {kind: [] for kind in MODES}
        for kit in kits:
            playable = kit_playable.recipe_notes(recipes[kit])
            for tsv in sorted(os.listdir(os.path.join(a.val_kits, kit))):
                if not tsv.endswith(".tsv"):
                    continue
                ref = os.path.join(tmp, f"{kit}.{tsv}")
                with open(ref, "w") as f:
                    for line in open(os.path.join(a.val_kits, kit, tsv)):
                        p = line.split("\t")
                        if len(p) >= 3 and int(float(p[1])) in playable:
                            f.write(line)
                for kind in MODES:
                    audio = os.path.join(a.val_kits, kit, f"{tsv[:-4]}.{kind}.flac")
                    if os.path.exists(audio):
                        files[kind].append((audio, ref))

        def f_per_group(threshold):
            path = os.path.join(tmp, f"model_{threshold:g}.txt")
            trial = lines
            for _, key in MODES.values():
                trial = export_model.with_line(trial, key, [threshold] * len(dataset.GROUPS))
            open(path, "w").write("\n".join(trial))
            out = {}
            for kind, (preset, _) in MODES.items():
                pairs = os.path.join(tmp, f"pairs_{threshold:g}_{kind}.tsv")
                with open(pairs, "w") as pf:
                    for i, (audio, ref) in enumerate(files[kind]):
                        est = os.path.join(tmp, f"est_{threshold:g}_{kind}_{i}.tsv")
                        subprocess.run([a.transcribe, audio, "--model", path, "--preset", preset, "--tsv", "-q", "-o", est], check=True)
                        pf.write(f"{ref}\t{est}\n")
                r = json.loads(subprocess.run([a.transcribe, "--score-pairs", pairs, "--json"], check=True,
                                              capture_output=True, text=True).stdout)
                out[kind] = [r[g]["f"] for g in evaluate.GROUP_NAMES]
            return out

        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            scores = dict(zip(GRID, pool.map(f_per_group, GRID)))
    for kind, (_, key) in MODES.items():
        best = [float(GRID[int(np.argmax([scores[t][kind][g] for t in GRID]))]) for g in range(len(dataset.GROUPS))]
        for g, name in enumerate(evaluate.GROUP_NAMES):
            print(kind, name, {float(t): round(scores[t][kind][g], 3) for t in GRID}, "->", best[g])
        lines = export_model.with_line(lines, key, best)
    open(a.out or a.model, "w").write("\n".join(lines))
    print("wrote", a.out or a.model)


if __name__ == "__main__":
    main()
