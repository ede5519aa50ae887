#!/usr/bin/python3
"""Train the metal namer: which hi-hat or cymbal sounded at a metal note, from 280 ms of the hit.

The onset networks hear at most 70 ms of a hit, and a stick on an unseen ride is heard as a
closed hi-hat: the two differ most in how long they ring. Offline the whole song is there, so
vdrum-transcribe asks a second, small network about each hi-hat or cymbal note it wrote: the
front end's bands (feature version 1) around the note, averaged over bins of time from 23 ms
before the onset to 280 ms after it, give five sigmoids (closed, open, pedal hi-hat, crash,
ride). plugins/transcribe/metal_namer.hpp runs it.

usage: train_metal_namer.py OUT.txt --corpus DIR [--corpus DIR ...] [--tool build/bin/vdrum-dsp-features]
                            [--cache DIR] [--steps N] [--seed S]
       train_metal_namer.py --example DIR   (a small random namer and its outputs, for tests/plugin)
Each corpus is a render_kits.py corpus (kits made from the dev kits only); its truth's metal notes
that the kit sounds (kit_playable) are the examples, drums alone and mixes, notes within 10 ms of
each other one example of several sounds.
"""
import argparse
import collections
import glob
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dataset  # noqa: E402
import kit_playable  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
SOUNDS = [2, 3, 4, 8, 9]  # dataset.CLASSES: closed, open, pedal hi-hat, crash, ride
# --sounds toms: a namer of the snares and toms instead (measured, "The tom namer").
SOUND_SETS = {"metals": list(SOUNDS), "toms": [1, 5, 6, 7]}
# Bins of feature frames (2.9 ms) relative to the frame that holds the onset: [first, last).
BINS = [(-8, -3), (-3, 0), (0, 3), (3, 6), (6, 12), (12, 24), (24, 48), (48, 96)]
FLOOR = -120.0  # the onset network's floor_db: band energies below are raised to it
MERGE_S = 0.010


def pooled(feats, frame, bins=None):
    """The namer's input: each bin's mean bands, less the loudest band of the onset's bin."""
    bins = bins or BINS
    onset_bin = next(i for i, (a, b) in enumerate(bins) if a <= 0 < b)
    n = len(feats)
    out = []
    for a, b in bins:
        lo, hi = frame + a, frame + b
        seg = feats[max(0, lo):max(0, min(n, hi))]
        pad = (hi - lo) - len(seg)
        s = np.maximum(seg, FLOOR).sum(0) if len(seg) else np.zeros(feats.shape[1])
        out.append((s + pad * FLOOR) / (hi - lo))
    x = np.stack(out)
    return (x - x[onset_bin].max()).ravel().astype(np.float32)


def metal_hits(tsv, playable):
    """[(time_s, [sound indices])] of the truth's metal notes, merged within MERGE_S."""
    hits = sorted((t, SOUNDS.index(c)) for t, c, _ in dataset.onsets(tsv, playable) if c in SOUNDS)
    out = []
    for t, s in hits:
        if out and t - out[-1][0] <= MERGE_S:
            out[-1][1].add(s)
        else:
            out.append((t, {s}))
    return out


def corpus_clips(corpus, max_kits=None):
    recipes = json.load(open(os.path.join(corpus, "kits.json")))
    kits = sorted(k for k in recipes if os.path.isdir(os.path.join(corpus, k)))[:max_kits]
    for tsv in sorted(t for k in kits for t in glob.glob(os.path.join(corpus, k, "*.tsv"))):
        kit = os.path.basename(os.path.dirname(tsv))
        playable = kit_playable.recipe_notes(recipes[kit])
        for part in ("drums", "mix"):
            audio = tsv[:-4] + f".{part}.flac"
            if os.path.exists(audio):
                yield kit, tsv, audio, part, playable


def frame_of(t):
    return int(round(t * dataset.RATE)) // dataset.hop(1)


def load_examples(corpora, tool, cache, jitter, max_kits=None):
    xs, ys, kits = [], [], []
    for corpus in corpora:
        for kit, tsv, audio, _, playable in corpus_clips(corpus, max_kits):
            feats = dataset.features(tool, audio, cache)
            for t, sounds in metal_hits(tsv, playable):
                for d in jitter:
                    xs.append(pooled(feats, frame_of(t) + d))
                    y = np.zeros(len(SOUNDS), np.float32)
                    y[list(sounds)] = 1
                    ys.append(y)
                    kits.append(kit)
    return np.array(xs), np.array(ys), kits


def write_model(path, mean, scale, layers, magic="vdrum-metal-namer", outputs_word="sounds", bins=None):
    """A hit network's file (plugins/transcribe/hit_network.hpp): the metal namer's, or with another
    first word, outputs and bins the note verifiers'."""
    bins = bins or BINS
    with open(path, "w") as f:
        f.write(f"{magic} 1\n")
        f.write(f"bins {len(bins)} " + " ".join(f"{a} {b}" for a, b in bins) + "\n")
        f.write(f"bands {dataset.BANDS}\nfloor_db {FLOOR:g}\n")
        f.write(f"{outputs_word} {len(layers[-1][1])}\n")
        f.write("norm_mean " + " ".join(f"{v:.7g}" for v in mean) + "\n")
        f.write("norm_scale " + " ".join(f"{v:.7g}" for v in scale) + "\n")
        f.write(f"layers {len(layers)}\n")
        for w, b, act in layers:  # w: [out][in], torch's Linear order
            f.write(f"dense {w.shape[1]} {w.shape[0]} {act}\n")
            f.write(" ".join(f"{v:.7g}" for v in w.ravel()) + "\n")
            f.write(" ".join(f"{v:.7g}" for v in b) + "\n")
        f.write("end\n")


def read_model(path):
    lines = open(path).read().split("\n")
    kv = {}
    i = 0
    layers = []
    while i < len(lines):
        p = lines[i].split()
        i += 1
        if not p:
            continue
        if p[0] == "end":
            break
        if p[0] == "dense":
            n_in, n_out, act = int(p[1]), int(p[2]), p[3]
            w = np.array(lines[i].split(), float).reshape(n_out, n_in).T
            b = np.array(lines[i + 1].split(), float)
            i += 2
            layers.append((w, b, act))
        else:
            kv[p[0]] = p[1:]
    return np.array(kv["norm_mean"], float), np.array(kv["norm_scale"], float), layers


def namer_outputs(model, x):
    mean, scale, layers = model
    h = (x - mean) * scale
    for w, b, act in layers:
        h = h @ w + b
        h = np.maximum(h, 0) if act == "relu" else 1 / (1 + np.exp(-h)) if act == "sigmoid" else h
    return h


def fit(x, y, hidden, steps, seed):
    """(mean, scale, layers) of a dense network, two hidden ReLU layers of `hidden` and one sigmoid
    per column of y, trained on x (normalised by mean and scale) with noise and dropout."""
    import torch
    torch.manual_seed(seed)
    mean = x.mean(0)
    scale = 1 / (x.std(0) + 1e-3)
    xt = torch.tensor((x - mean) * scale, dtype=torch.float32)
    yt = torch.tensor(y)
    net = torch.nn.Sequential(torch.nn.Linear(x.shape[1], hidden), torch.nn.ReLU(), torch.nn.Dropout(0.2),
                              torch.nn.Linear(hidden, hidden), torch.nn.ReLU(), torch.nn.Linear(hidden, y.shape[1]))
    opt = torch.optim.AdamW(net.parameters(), lr=1e-3, weight_decay=1e-3)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=2e-3, total_steps=steps)
    gen = torch.Generator().manual_seed(seed)
    loss_fn = torch.nn.BCEWithLogitsLoss()
    for step in range(steps):
        idx = torch.randint(0, len(xt), (512,), generator=gen)
        noisy = xt[idx] + 0.1 * torch.randn(512, xt.shape[1], generator=gen)
        loss = loss_fn(net(noisy), yt[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 1000 == 0 or step == steps - 1:
            print(f"step {step} loss {loss.item():.4f}", flush=True)
    net.eval()
    lin = [m for m in net if isinstance(m, torch.nn.Linear)]
    acts = ["relu"] * (len(lin) - 1) + ["sigmoid"]
    return mean, scale, [(m.weight.detach().numpy(), m.bias.detach().numpy(), act) for m, act in zip(lin, acts)]


def train(a):
    x, y, _ = load_examples(a.corpus, a.tool, a.cache, jitter=(-2, -1, 0, 1, 2), max_kits=a.max_kits)
    print(f"{len(x)} examples (5 shifts each); sounds:", dict(zip([dataset.CLASSES[c] for c in SOUNDS], y.sum(0).astype(int))))
    write_model(a.out, *fit(x, y, a.hidden, a.steps, a.seed))
    print("wrote", a.out)


def write_example(out_dir, seed=7):
    """A small random namer, random frames and what read_model/namer_outputs give for them: the C++
    MetalNamer must give the same (tests/plugin/test_metal_namer.cpp)."""
    rng = np.random.default_rng(seed)
    n_in = len(BINS) * dataset.BANDS
    layers = [(rng.normal(0, 0.05, (8, n_in)), rng.normal(0, 0.1, 8), "relu"),
              (rng.normal(0, 0.5, (len(SOUNDS), 8)), rng.normal(0, 0.5, len(SOUNDS)), "sigmoid")]
    model_path = os.path.join(out_dir, "metal_namer_example.txt")
    write_model(model_path, rng.normal(-40, 5, n_in), rng.uniform(0.01, 0.05, n_in), layers)
    model = read_model(model_path)
    frames = rng.uniform(-135, 0, (150, dataset.BANDS)).astype(np.float32)
    with open(os.path.join(out_dir, "metal_namer_example_io.txt"), "w") as f:
        f.write(f"frames {len(frames)} {dataset.BANDS}\n" + " ".join(f"{v:.7g}" for v in frames.ravel()) + "\n")
        onsets = [-20, -3, 0, 7, 60, 140, 149, 160]
        f.write(f"cases {len(onsets)}\n")
        for o in onsets:
            p = namer_outputs(model, pooled(frames, o)[None])[0]
            f.write(f"{o} " + " ".join(f"{v:.7g}" for v in p) + "\n")
    print("wrote", model_path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", nargs="?")
    ap.add_argument("--example", metavar="DIR")
    ap.add_argument("--corpus", action="append", default=[])
    ap.add_argument("--tool", default=os.path.join(ROOT, "build/bin/vdrum-dsp-features"))
    ap.add_argument("--cache", default=os.path.expanduser("~/.cache/vdrum-features"))
    ap.add_argument("--steps", type=int, default=6000)
    ap.add_argument("--hidden", type=int, default=64)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-kits", type=int, default=None, help="the first N kits of each corpus")
    ap.add_argument("--sounds", choices=sorted(SOUND_SETS), default="metals")
    a = ap.parse_args()
    dataset.FEATURE_VERSION = 1
    SOUNDS[:] = SOUND_SETS[a.sounds]
    if a.example:
        write_example(a.example)
    else:
        train(a)


if __name__ == "__main__":
    main()
