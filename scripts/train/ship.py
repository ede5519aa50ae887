#!/usr/bin/python3
"""Export the final network with thresholds and timing chosen on kits it was not trained on.

usage: ship.py FINAL.pt OUT.txt --corpus DIR --tool TOOL [--cache DIR] [--val-kits DIR] FOLD.pt:KIT[,KIT]...
The final network is trained on every dev kit, so it has no held-out data of its own.
An ensemble is several networks trained alike from other seeds, their activations averaged:
FINAL as A.pt,B.pt,C.pt and each fold as A.pt,B.pt,C.pt:KIT.
Each leave-one-kit-out fold network is run on its left-out kit's songs; the activations of
all folds are pooled, and one threshold per group (drums alone, full mix) is chosen to
maximise F on the pool, as is the onset offset. Pooling weighs every hit alike, where
averaging each fold's own choice let one odd kit pull a group's threshold far off. Each
group's rise gate is the best on the pool among those with which the final networks give no
hit inside steady white noise. --val-kits adds kits that no network trained on (made by
render_kits.py): the final networks' activations on them join both pools; the timing offset
stays the folds'. --val-kits-for limits that to some groups (the others keep the folds' pools).
"""
import argparse
import json
import os
import sys
import tempfile

import numpy as np
import soundfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import evaluate  # noqa: E402
import export_model  # noqa: E402
import load_corpus  # noqa: E402
import model  # noqa: E402
import train  # noqa: E402


SPLIT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "dev-split.json")
RISE_GRID_DB = [evaluate.NO_MIN_RISE_DB, 0.0, 1.0, 2.0, 3.0, 6.0]
# Steady noise is no drum: past its first STEADY_AFTER_S, a burst of white noise must give no
# hit (PercussionDetector's contract; tests/plugin "steady noise inside a burst"). Our own
# noise, two levels, NOISE_BURSTS bursts of each (by default) of NOISE_BURST_S.
NOISE_BURSTS, NOISE_BURST_S, NOISE_GAP_S, STEADY_AFTER_S = 10, 0.3, 0.8, 0.06
NOISE_RMS = (0.02, 0.2)


def write_steady_noise(path, bursts=NOISE_BURSTS):
    """Writes white-noise bursts in silence to `path`, `bursts` of each level; returns the
    (start, end) in seconds of each burst's steady part. More bursts begin with the same ones."""
    rng = np.random.default_rng(20261218)
    period = NOISE_BURST_S + NOISE_GAP_S
    audio = np.zeros((int(dataset.RATE * (NOISE_GAP_S + period * bursts * len(NOISE_RMS))), 2), np.float32)
    steady = []
    for b in range(bursts * len(NOISE_RMS)):
        start = NOISE_GAP_S + b * period
        n = int(dataset.RATE * NOISE_BURST_S)
        i = int(dataset.RATE * start)
        audio[i:i + n] = rng.normal(0.0, NOISE_RMS[b % len(NOISE_RMS)], (n, 2))
        steady.append((start + STEADY_AFTER_S, start + NOISE_BURST_S))
    soundfile.write(path, audio, dataset.RATE)
    return steady


def steady_noise(tool, work_dir, bursts=NOISE_BURSTS):
    """Band features of write_steady_noise's bursts, and their steady parts."""
    path = os.path.join(work_dir, "steady_noise.flac")
    steady = write_steady_noise(path, bursts)
    return dataset.features(tool, path, work_dir), steady


def hits_in_steady_noise(p, x, steady, thresholds, offset, g, min_rise, vbands):
    est = evaluate.pick(p, thresholds, offset, only_group=g, x=x, min_rise=min_rise, vbands=vbands)
    return sum(1 for t, _, _ in est if any(a <= t < b for a, b in steady))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("final")
    ap.add_argument("out")
    ap.add_argument("folds", nargs="+", help="FOLD.pt:KIT")
    ap.add_argument("--corpus", required=True)
    ap.add_argument("--tool", required=True)
    ap.add_argument("--cache", default=os.path.expanduser("~/.cache/vd-feat"))
    ap.add_argument("--hold-songs", action="store_true", help="the folds were trained with train.py --hold-songs")
    ap.add_argument("--val-kits", action="append", default=[],
                    help="a render_kits.py corpus no network trained on: the final networks' activations on it join "
                         "the pools that choose thresholds and rise gates (repeatable)")
    ap.add_argument("--val-kits-for", action="append", choices=evaluate.GROUP_NAMES, default=[],
                    help="the groups whose pools the --val-kits join (repeatable; default every group)")
    ap.add_argument("--picker", choices=["peak", "rise"], default="peak",
                    help="the detector's picker (OnsetNetwork::Picker): rise spends the peak's frame on look-ahead")
    ap.add_argument("--transcribe", default=None,
                    help="vdrum-transcribe: steady noise is heard by the detector itself, on the model file each "
                         "trial's gates make (both presets), rather than by this script's mirror of its picker")
    ap.add_argument("--noise-bursts", type=int, default=NOISE_BURSTS,
                    help="bursts of each level in the steady noise that must give no hit (a rare false hit needs many)")
    ap.add_argument("--max-latency", type=int, default=None,
                    help="refuse a model whose latency at 44.1 kHz (PercussionDetector's) exceeds this many frames")
    a = ap.parse_args()
    evaluate.PICKER = a.picker
    held = load_corpus.held_songs(json.load(open(SPLIT))) if a.hold_songs else None
    val, acts = [], []
    for spec in a.folds:
        paths, kit = spec.rsplit(":", 1)
        nets = model.load_ensemble(paths)
        dataset.use_feature_version_of(nets)
        items = load_corpus.load(a.corpus, kit.split(","), a.tool, a.cache)
        if held is not None:
            items = [it for it in items if it["song"] in held]
        for it in items:
            it["hits"] = dataset.onsets(it["tsv"], it["playable"])
            val.append(it)
            acts.append(np.mean([train.activations(n, it["x"]) for n in nets], axis=0))
    # Timing first (drums alone, matched at a neutral threshold), then the thresholds.
    offset = train.onset_offset(val, acts)
    final = model.load_ensemble(a.final)
    for d in a.val_kits:
        for it in load_corpus.load(d, load_corpus.augmented_kits(d), a.tool, a.cache):
            it["hits"] = dataset.onsets(it["tsv"], it["playable"])
            it["val_kit"] = True
            val.append(it)
            acts.append(np.mean([train.activations(n, it["x"]) for n in final], axis=0))
    val_groups = {evaluate.GROUP_NAMES.index(g) for g in a.val_kits_for} or set(range(len(dataset.GROUPS)))

    def pool(g):  # group g's pool: the folds' items, and the val kits' if g takes them
        return [(it, p) for it, p in zip(val, acts) if g in val_groups or not it.get("val_kit")]
    thr = {}
    for kind in ("drums", "mix"):
        sel = [(i, p) for i, p in zip(val, acts) if i["kind"] == kind]
        thr[kind] = train.choose([s[0] for s in sel], [s[1] for s in sel], offset)
        if len(val_groups) < len(dataset.GROUPS):
            folds = [(i, p) for i, p in sel if not i.get("val_kit")]
            own = train.choose([s[0] for s in folds], [s[1] for s in folds], offset)
            thr[kind] = [t if g in val_groups else own[g] for g, t in enumerate(thr[kind])]
        r = train.score([s[0] for s in sel], [s[1] for s in sel], thr[kind], offset, 0.05)
        print(kind, "pooled folds:", {k: round(v, 3) for k, v in r["F"].items()}, "F3", round(r["F3"], 3),
              "F5", round(r["F5"], 3), "thresholds", [round(t, 2) for t in thr[kind]])
    # The rise gate per group: the value that gives the best F summed over both pools, among
    # those with which the shipped networks hear no hit in steady noise (in either mode).
    tmp = tempfile.TemporaryDirectory()
    noise_x, steady = steady_noise(a.tool, tmp.name, a.noise_bursts)
    noise_x = np.array(noise_x)  # read now: the cached features go with the directory
    noise_p = np.mean([train.activations(n, noise_x) for n in final], axis=0)
    vbands = export_model.velocity_bands()
    min_rise = [evaluate.NO_MIN_RISE_DB] * len(dataset.CLASSES)

    def noise_hits_of(g, trial):
        if not a.transcribe:  # this script's mirror of the detector's picker
            return sum(hits_in_steady_noise(noise_p, noise_x, steady, thr[kind], offset, g, trial, vbands)
                       for kind in ("drums", "mix"))
        import quiet_gates  # the detector itself, on the model file these gates make
        trial_path = os.path.join(tmp.name, "trial.txt")
        export_model.export(final, trial_path, thr["drums"], thr["mix"], offset, trial, a.picker)
        return quiet_gates.hits_per_group(a.transcribe, trial_path, os.path.join(tmp.name, "steady_noise.flac"), steady)[g]
    for g, members in enumerate(dataset.GROUPS):
        scores, noise_hits = {}, {}
        for gate in RISE_GRID_DB:
            trial = list(min_rise)
            for c in members:
                trial[c] = gate
            f = 0.0
            for kind in ("drums", "mix"):
                c3 = np.zeros(3)
                for it, p in pool(g):
                    if it["kind"] == kind:
                        est = evaluate.pick(p, thr[kind], offset, only_group=g, x=it["x"], min_rise=trial, vbands=vbands)
                        c3 += evaluate.counts(it["hits"], est)[0][g]
                f += evaluate.fscores(c3[None])[0]
            scores[gate] = f / 2
            noise_hits[gate] = noise_hits_of(g, trial)
        quiet = [v for v in RISE_GRID_DB if noise_hits[v] == 0] or [RISE_GRID_DB[-1]]
        best = max(quiet, key=lambda v: scores[v])
        for c in members:
            min_rise[c] = best
        print(evaluate.GROUP_NAMES[g], "rise gate (dB):", {k: round(v, 3) for k, v in scores.items()},
              "hits in steady noise:", noise_hits, "->", best)
        if noise_hits[best]:
            print(f"ship.py: warning: {evaluate.GROUP_NAMES[g]} still fires {noise_hits[best]} times in steady noise")
    # The decision waits for the onset's hop, the look-ahead and the peak picker's frame; the
    # note leaves then, the onset's place in its hop after the hop's start.
    hop = dataset.hop(final[0].feature_version)
    latency = (final[0].lookahead + (2 if a.picker == "peak" else 1)) * hop - int(np.floor(offset * hop + 0.5))  # std::lround
    print("latency", latency, "frames at 44.1 kHz")
    if a.max_latency is not None and latency > a.max_latency:
        sys.exit(f"ship.py: latency {latency} frames exceeds --max-latency {a.max_latency}; nothing written")
    export_model.export(final, a.out, thr["drums"], thr["mix"], offset, min_rise, a.picker)
    print("offset", round(offset, 3), "hops; wrote", a.out)


if __name__ == "__main__":
    main()
