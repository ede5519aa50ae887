"""Scores networks alone and averaged (an ensemble) on a fold's validation files, as train.py does.

usage: ensemble_eval.py --corpus DIR --tool BIN --cache DIR --val-kit KIT [--hold-songs] NET.pt...

Each network alone and the mean of their activations are scored the same way (thresholds and
timing chosen on the validation files themselves, as train.py reports a fold), so the rows
compare: whether averaging seeds gains more than the seed-to-seed spread.
"""
import argparse
import json
import os

import numpy as np

import dataset
import load_corpus
import model
import train

HERE = os.path.dirname(os.path.abspath(__file__))


def fold_report(val, acts):
    offset = train.onset_offset(val, acts)
    out = {}
    for kind in ("drums", "mix"):
        sel = [(i, p) for i, p in zip(val, acts) if i["kind"] == kind]
        th = train.choose([s[0] for s in sel], [s[1] for s in sel], offset)
        out[kind] = train.score([s[0] for s in sel], [s[1] for s in sel], th, offset, 0.05)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--corpus", required=True)
    ap.add_argument("--tool", required=True)
    ap.add_argument("--cache", required=True)
    ap.add_argument("--val-kit", required=True)
    ap.add_argument("--hold-songs", action="store_true")
    ap.add_argument("nets", nargs="+")
    a = ap.parse_args()
    nets = model.load_ensemble(a.nets)
    dataset.use_feature_version_of(nets)
    split = json.load(open(os.path.join(HERE, "dev-split.json")))
    val = load_corpus.load(a.corpus, [a.val_kit], a.tool, a.cache)
    if a.hold_songs:
        held = load_corpus.held_songs(split)
        val = [it for it in val if it["song"] in held]
    for it in val:
        it["hits"] = dataset.onsets(it["tsv"])
    per_net = [[train.activations(net, it["x"]) for it in val] for net in nets]
    rows = {os.path.basename(p): fold_report(val, acts) for p, acts in zip(a.nets, per_net)}
    mean_acts = [np.mean([acts[i] for acts in per_net], axis=0) for i in range(len(val))]
    rows["ensemble"] = fold_report(val, mean_acts)
    for name, r in rows.items():
        print(f"{a.val_kit:24s} {name:40s} drums F3 {r['drums']['F3']:.3f} F5 {r['drums']['F5']:.3f}"
              f"  mix F3 {r['mix']['F3']:.3f} F5 {r['mix']['F5']:.3f}", flush=True)


if __name__ == "__main__":
    main()
