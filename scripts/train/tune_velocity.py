#!/usr/bin/python3
"""How well the notes' velocities follow how hard the drums were hit, by how long a hit's level is
read after its onset (percussion_detector.cpp: the loudest frame of the class's velocity bands
from the onset's frame to SPAN hops after it, where the latency has heard them).

usage: tune_velocity.py VAL_KITS_DIR [--model live|render] [--spans 2,3,4,...] [--peaks] [--cache DIR] [--jobs 2]
VAL_KITS_DIR: a render_kits.py corpus of kits no network heard (vd-val). Runs vdrum-transcribe over
every clip (--live, or --no-song-pass: the plugin's Render notes) and vdrum-dsp-features, matches
each note to the reference hit of its group within 30 ms, and prints per part and group the median
over clips of the rank correlation (Spearman) between the reference velocity and the level read
over each span; "notes" is the detector's own velocity, as shipped. A clip counts for a group
where 10 notes or more match and the reference velocities vary. Ranks within a clip, since a
kit's loudness is its own.
--peaks (for Live, which decides 9 ms into a hit, before its bands have their level): the peak
of the input's absolute value over [onset - 3 ms, onset + 9 ms] instead, through each filter of
FILTERS (second-order Butterworth sections). The detector runs lp300 for Live's kicks
(vdrum/dsp/lowpass_peak.hpp); the other groups' were tried and not shipped (scripts/train/README.md,
"Live velocities from the input's peaks", "Live's kicks from the input's low-passed peak").
"""
import argparse
import collections
import concurrent.futures
import os
import subprocess
import sys

import numpy as np
import soundfile
from scipy.signal import butter, sosfilt
from scipy.stats import spearmanr

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dataset  # noqa: E402
from evaluate import GROUP_NAMES as GROUPS  # noqa: E402
from export_model import read_line  # noqa: E402
from tune_song_pass import read_notes, sounding_notes, val_clips  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
NOTE_CLASS = dataset.NOTE_CLASS
CLASS_GROUP = {c: g for g, members in enumerate(dataset.GROUPS) for c in members}
MATCH_S = 0.03
BANDS = dataset.BANDS  # version 1's bands, the first of every version's
# --peaks: name -> ((kind, hz), ...), cascaded second-order sections
FILTERS = {"raw": (), "lp150": (("low", 150),), "lp300": (("low", 300),), "bp200-5k": (("high", 200), ("low", 5000)),
           "hp2k": (("high", 2000),), "hp5k": (("high", 5000),)}
PEAK_FROM_S, PEAK_TO_S = -0.003, 0.009


def filtered(x, rate, sections):
    for kind, hz in sections:
        x = sosfilt(butter(2, hz, kind, fs=rate, output="sos"), x)
    return x


def model_file(which):
    return os.path.join(ROOT, "plugins", "dsp", "model", "onset_net.txt" if which == "live" else "onset_net_offline.txt")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("val_kits")
    ap.add_argument("--model", choices=("live", "render"), default="render")
    ap.add_argument("--spans", default="2,3,4,6,8,10,12,16,20,24")
    ap.add_argument("--peaks", action="store_true")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--cache", default=os.path.expanduser("~/.cache/vd-velocity"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    spans = [int(s) for s in a.spans.split(",")]
    lines = open(model_file(a.model)).read().splitlines()
    vb = [int(v) for v in read_line(lines, "velocity_bands")]
    bands = [(vb[2 * c], vb[2 * c + 1]) for c in range(len(vb) // 2)]
    hop = dataset.HOPS[1]
    offset = read_line(lines, "onset_offset_hops")[0] * hop
    os.makedirs(a.cache, exist_ok=True)
    clips = list(val_clips(a.val_kits))
    mode = ["--live"] if a.model == "live" else ["--no-song-pass"]

    def run(clip):
        kit, name, part, ref, audio = clip
        key = os.path.join(a.cache, f"{os.path.basename(a.val_kits.rstrip('/'))}_{kit}_{name}.{part}")
        if not os.path.exists(key + f".{a.model}.tsv"):
            subprocess.run([os.path.join(a.build, "bin", "vdrum-transcribe"), audio, "--tsv", "-q", "-o", key + f".{a.model}.tsv"] + mode, check=True)
        if not os.path.exists(key + ".f32"):
            subprocess.run([os.path.join(a.build, "bin", "vdrum-dsp-features"), audio, key + ".f32"], check=True, capture_output=True)
        return key

    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        keys = list(ex.map(run, clips))

    rho = collections.defaultdict(list)  # (part, group, measure) -> per clip
    for (kit, name, part, ref_path, audio), key in zip(clips, keys):
        ref = collections.defaultdict(list)
        for t, g, velocity in read_notes(ref_path, (2,), sounding_notes(ref_path)):
            ref[g].append((t, velocity))
        power = 10.0 ** (np.fromfile(key + ".f32", dtype=np.float32).reshape(-1, BANDS) / 10.0)
        if a.peaks:
            x, rate = soundfile.read(audio, always_2d=True)
            signals = {name: np.abs(filtered(x.mean(1), rate, sections)) for name, sections in FILTERS.items()}
        rows = collections.defaultdict(list)
        for line in open(key + f".{a.model}.tsv"):
            f = line.split("\t")
            note = int(f[1])
            if note not in NOTE_CLASS:
                continue
            c = NOTE_CLASS[note]
            g, t = CLASS_GROUP[c], float(f[0])
            if not ref[g]:
                continue
            rt = np.array([r for r, _ in ref[g]])
            i = int(np.argmin(np.abs(rt - t)))
            j = int(round((t * 44100 - offset) / hop))
            if abs(rt[i] - t) > MATCH_S or j < 0 or j + max(spans) >= len(power):
                continue
            lo, hi = bands[c]
            if a.peaks:
                s0, s1 = max(0, int(round((t + PEAK_FROM_S) * rate))), int(round((t + PEAK_TO_S) * rate))
                rows[g].append([ref[g][i][1], int(f[2])] + [float(signals[name][s0:s1].max()) for name in FILTERS])
                continue
            level = power[j:j + max(spans) + 1, lo:hi + 1].sum(1)
            rows[g].append([ref[g][i][1], int(f[2])] + [float(level[:s + 1].max()) for s in spans])
        for g, r in rows.items():
            r = np.array(r, dtype=float)
            if len(r) < 10 or r[:, 0].std() == 0:
                continue
            for m in range(1, r.shape[1]):
                rho[(part, g, m)].append(spearmanr(r[:, 0], r[:, m]).correlation)

    names = ["notes"] + (list(FILTERS) if a.peaks else [f"span {s}" for s in spans])
    print(f"{a.model}: median over clips of Spearman(reference velocity, level); clips counted")
    for part in ("drums", "mix"):
        print(f"{part:6s} " + " ".join(f"{n:>8s}" for n in names))
        for g, gname in enumerate(GROUPS):
            vals = [rho[(part, g, m)] for m in range(1, len(names) + 1)]
            if vals[0]:
                print(f"  {gname:4s} " + " ".join(f"{np.nanmedian(v):8.2f}" for v in vals) + f"   {len(vals[0])}")


if __name__ == "__main__":
    main()
