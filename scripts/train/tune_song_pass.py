#!/usr/bin/python3
"""The figures behind vdrum-transcribe's whole-song pass (plugins/transcribe/song_pass.hpp).

usage: tune_song_pass.py VAL_KITS_DIR [--model MODEL.txt] [--live-model MODEL.txt]
                         [--tool build/bin/vdrum-dsp-run] [--cache DIR] [--jobs 2]
VAL_KITS_DIR: a render_kits.py corpus of kits no network heard (vd-val). Runs the offline model
over every clip with a candidate floor of 0.3 (vdrum-dsp-run --floor 0.3, the minimum interval at
5 ms); each clip (a dev song's 30 s excerpt, a pattern, a fill) is a song. Prints, per part (drums alone, mix) and group:
  - of the weak peaks (0.5..1 of the threshold), how many are hits, by their support (how many
    of -2P, -P, +P, +2P hold a sure hit; P the commonest gap of 1..5 s between sure hits);
  - F at 50 ms with the weak peaks taken at MIN_STRENGTH/MIN_SUPPORT, for a grid of both, and
    with none taken (each hit alone);
  - of the weak peaks, how many are hits where the second opinion (--live-model) has a hit of
    the group within 30 ms and where it has none, and F with support 4 or a confirmation at
    MIN_CONFIRMED_STRENGTH (a grid), the rule vdrum-transcribe runs;
  - for the cymbals, of the weak peaks those rules leave, how many are hits on a hi-hat note
    (one those rules keep, within 30 ms) and elsewhere, and F with those on a hi-hat note taken
    at MIN_COINCIDENT_STRENGTH (a grid).
The period and support are those of song_pass.cpp; the minimum interval (30 ms) is applied to
the notes of a group; notes are matched as in training (evaluate.py: mir_eval at 50 ms).
"""
import argparse
import collections
import concurrent.futures
import functools
import glob
import itertools
import json
import os
import subprocess
import sys

import mir_eval
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dataset  # noqa: E402
import kit_playable  # noqa: E402
from evaluate import GROUP_NAMES as GROUPS  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
NOTE_GROUP = {n: next(g for g, members in enumerate(dataset.GROUPS) if c in members) for n, c in dataset.NOTE_CLASS.items()}
WINDOW_S, MIN_INTERVAL_S, CONFIRM_S = 0.05, 0.030, 0.03
MIN_PERIOD_S, MAX_PERIOD_S, BIN_S, TOLERANCE_S = 1.0, 5.0, 0.01, 0.03


def period_s(sure):
    """song_pass.cpp repetition_period_s()."""
    if len(sure) < 8:
        return 0.0
    d = (sure[None, :] - sure[:, None]).ravel()
    d = d[(d >= MIN_PERIOD_S) & (d <= MAX_PERIOD_S)]
    if len(d) < 8:
        return 0.0
    bins = int(round((MAX_PERIOD_S - MIN_PERIOD_S) / BIN_S)) + 1
    count = np.bincount(np.minimum(bins - 1, ((d - MIN_PERIOD_S) / BIN_S).astype(int)), minlength=bins)
    return MIN_PERIOD_S + (int(np.argmax(count[:-1] + count[1:])) + 1) * BIN_S


def support(sure, p, t):
    if p <= 0 or not len(sure):
        return 0
    return sum(bool(np.min(np.abs(sure - (t + k * p))) <= TOLERANCE_S) for k in (-2, -1, 1, 2))


def val_clips(val_kits):
    """(kit, clip, part, reference.tsv, audio) of every clip of a render_kits.py corpus, drums and mix."""
    for ref in sorted(glob.glob(os.path.join(val_kits, "*", "*.tsv"))):
        kit, clip = ref.split(os.sep)[-2], os.path.basename(ref)[:-4]
        for part in ("drums", "mix"):
            audio = os.path.join(val_kits, kit, f"{clip}.{part}.flac")
            if os.path.exists(audio):
                yield kit, clip, part, ref, audio


def read_notes(path, cols, playable=range(128)):
    rows = [line.rstrip("\n").split("\t") for line in open(path) if line.strip()]
    return [(float(r[0]), NOTE_GROUP[int(r[1])]) + tuple(float(r[c]) for c in cols) for r in rows
            if int(r[1]) in NOTE_GROUP and int(r[1]) in playable]


@functools.lru_cache(maxsize=None)
def _recipes(val_kits):
    return json.load(open(os.path.join(val_kits, "kits.json")))


def sounding_notes(ref):
    """The notes a val clip's kit sounds (kit_playable: a kit whose toms came from ElectricEmpireKit
    has none), so that a silent note is no hit to find, as in training."""
    kit_dir = os.path.dirname(os.path.abspath(ref))
    return kit_playable.recipe_notes(_recipes(os.path.dirname(kit_dir))[os.path.basename(kit_dir)])


def truth(ref):
    """(time, group) of the reference's notes that sound."""
    return read_notes(ref, (), sounding_notes(ref))


def thinned(times):
    keep, last = [], -1e9
    for t in sorted(times):
        if t - last >= MIN_INTERVAL_S:
            keep.append(t)
            last = t
    return keep


def counts(ref, est):
    """(matched, n_ref, n_est) at WINDOW_S, mir_eval's matching as in evaluate.counts()."""
    ref, est = np.sort(np.asarray(ref, float)), np.sort(np.asarray(est, float))
    tp = len(mir_eval.util.match_events(ref, est, WINDOW_S)) if len(ref) and len(est) else 0
    return np.array([tp, len(ref), len(est)], float)


def f(c):
    return 2 * c[0] / max(1.0, c[1] + c[2])


def taken_by_song_pass(cand):
    """The candidates song_pass() keeps before its coincidence rule: sure, support 4, or confirmed at 0.7."""
    return (cand[:, 2] >= 1) | ((cand[:, 2] >= 0.5) & (cand[:, 4] >= 4)) | ((cand[:, 2] >= 0.7) & (cand[:, 3] > 0))


def cymbals_on_hi_hats(songs, hi_hat=GROUPS.index("HH"), cymbals=GROUPS.index("CY")):
    """The figures of kRepetitionRules' coincidence rule: weak cymbals on a hi-hat note."""
    for part in ("drums", "mix"):
        rates = np.zeros((2, 2))
        base, grid = np.zeros(3), {lo: np.zeros(3) for lo in (0.5, 0.6, 0.7, 0.8)}
        for (kit, p), clips in songs.items():
            if p != part:
                continue
            for refs, cand in clips:
                taken = taken_by_song_pass(cand)
                hats = np.sort(cand[taken & (cand[:, 1] == hi_hat), 0])
                mine = cand[cand[:, 1] == cymbals]
                kept = taken[cand[:, 1] == cymbals]
                notes = np.sort(mine[kept, 0])
                weak = mine[~kept & (mine[:, 2] >= 0.5)]
                on_hat = np.array([len(hats) > 0 and np.min(np.abs(hats - t)) <= CONFIRM_S and
                                   not (len(notes) and np.min(np.abs(notes - t)) <= CONFIRM_S) for t in weak[:, 0]], bool)
                ref = refs[cymbals]
                for t, on in zip(weak[:, 0], on_hat):
                    rates[int(on)] += [any(abs(r - t) <= WINDOW_S for r in ref), 1]
                base += counts(ref, thinned(notes))
                for lo in grid:
                    grid[lo] += counts(ref, thinned(np.concatenate([notes, weak[on_hat & (weak[:, 2] >= lo), 0]])))
        (h0, n0), (h1, n1) = rates
        print(f"{part:5s} CY weak peaks left that are hits: on a hi-hat note {h1 / max(1, n1):.2f} of {int(n1)}, "
              f"elsewhere {h0 / max(1, n0):.2f} of {int(n0)}; F {f(base):.3f}, with those on a hi-hat note at " +
              " ".join(f"{lo} {f(c) - f(base):+.4f}" for lo, c in grid.items()))


def val_kits_args(doc, extra):
    """The command line both tune scripts take: VAL_KITS_DIR, the models and tools, the cache;
    extra(ap) adds a script's own. Returns the arguments and the cache folder, made."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("val_kits")
    ap.add_argument("--model", default=os.path.join(ROOT, "plugins/dsp/model/onset_net_offline.txt"))
    ap.add_argument("--tool", default=os.path.join(ROOT, "build/bin/vdrum-dsp-run"))
    ap.add_argument("--cache", default=None, help="where candidates and notes go (default VAL_KITS_DIR/song_pass)")
    ap.add_argument("--jobs", type=int, default=2)
    extra(ap)
    a = ap.parse_args()
    cache = a.cache or os.path.join(a.val_kits, "song_pass")
    os.makedirs(cache, exist_ok=True)
    return a, cache


def main():
    a, cache = val_kits_args(__doc__, lambda ap: ap.add_argument(
        "--live-model", default=os.path.join(ROOT, "plugins/dsp/model/onset_net_confirm.txt"),
        help="the second opinion (default: the one vdrum-transcribe runs, onset_net_confirm.txt)"))
    jobs = [(kit, part, ref, audio, os.path.join(cache, f"{kit}.{clip}.{part}.tsv"))
            for kit, clip, part, ref, audio in val_clips(a.val_kits)]

    def run(job):
        for model, out, floor in ((a.model, job[4], "0.3"), (a.live_model, job[4][:-4] + ".live.tsv", "1")):
            if not os.path.exists(out):
                subprocess.run([a.tool, job[3], out + ".tmp", "--model", model, "--block", "4096", "--floor", floor,
                                "--set", "min_interval", "5" if floor != "1" else "30"], check=True, capture_output=True)
                os.rename(out + ".tmp", out)
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        list(ex.map(run, jobs))

    songs = collections.defaultdict(list)  # (kit, part) -> clips of [ref per group, candidates]
    for kit, part, ref, _, out in jobs:
        refs = [[t for t, g in truth(ref) if g == gi] for gi in range(5)]
        cand = np.array(read_notes(out, (3,))).reshape(-1, 3)  # time, group, strength
        live = np.array(read_notes(out[:-4] + ".live.tsv", ())).reshape(-1, 2)
        confirmed = np.array([bool(np.any((live[:, 1] == g) & (np.abs(live[:, 0] - t) <= CONFIRM_S))) for t, g, _ in cand])
        songs[(kit, part)].append((refs, np.column_stack([cand, confirmed]) if len(cand) else np.zeros((0, 4))))
    for clips in songs.values():  # each candidate's support, from its own clip's sure hits
        for i, (refs, cand) in enumerate(clips):
            sup = np.zeros(len(cand))
            for gi in range(5):
                mine = cand[:, 1] == gi
                sure = np.sort(cand[mine & (cand[:, 2] >= 1), 0])
                p = period_s(sure)
                sup[mine] = [support(sure, p, t) for t in cand[mine, 0]]
            clips[i] = (refs, np.column_stack([cand, sup]))  # time, group, strength, confirmed, support

    cymbals_on_hi_hats(songs)
    grid = list(itertools.product([0.3, 0.4, 0.5, 0.6], [1, 2, 3, 4]))
    confirm_grid = [0.5, 0.6, 0.7, 0.8, 0.9]
    for part in ("drums", "mix"):
        for gi, name in enumerate(GROUPS):
            by_support = np.zeros((5, 2))
            none = np.zeros(3)
            rules = {r: np.zeros(3) for r in grid}
            by_confirmation = np.zeros((2, 2))
            confirm_rules = {lo: np.zeros(3) for lo in confirm_grid}
            for (kit, p), clips in songs.items():
                if p != part:
                    continue
                for refs, cand in clips:
                    c = cand[cand[:, 1] == gi]
                    ref = refs[gi]
                    for t, _, s, conf, k in c[(c[:, 2] >= 0.5) & (c[:, 2] < 1)]:
                        hit = any(abs(r - t) <= WINDOW_S for r in ref)
                        by_support[int(k)] += [hit, 1]
                        by_confirmation[int(conf)] += [hit, 1]
                    none += counts(ref, thinned(c[c[:, 2] >= 1, 0]))
                    for lo, need in grid:
                        rules[(lo, need)] += counts(ref, thinned(c[(c[:, 2] >= 1) | ((c[:, 2] >= lo) & (c[:, 4] >= need)), 0]))
                    for lo in confirm_grid:
                        taken = (c[:, 2] >= 1) | ((c[:, 2] >= 0.5) & (c[:, 4] >= 4)) | ((c[:, 2] >= lo) & (c[:, 3] > 0))
                        confirm_rules[lo] += counts(ref, thinned(c[taken, 0]))
            rates = " ".join(f"{k}: {h / max(1, n):.2f} of {int(n)}" for k, (h, n) in enumerate(by_support))
            print(f"{part:5s} {name} weak peaks that are hits, by support: {rates}")
            print(f"{part:5s} {name} F each hit alone {f(none):.3f}; " +
                  " ".join(f"{lo}/{need} {f(c):.3f}" for (lo, need), c in rules.items()))
            (h0, n0), (h1, n1) = by_confirmation
            print(f"{part:5s} {name} weak peaks that are hits: confirmed {h1 / max(1, n1):.2f} of {int(n1)}, "
                  f"not {h0 / max(1, n0):.2f} of {int(n0)}; F support 4 or confirmed at " +
                  " ".join(f"{lo} {f(c):.3f}" for lo, c in confirm_rules.items()))


if __name__ == "__main__":
    main()
