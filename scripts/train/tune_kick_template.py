#!/usr/bin/python3
"""The figures behind vdrum-transcribe's kick template (plugins/transcribe/kick_template.hpp).

usage: tune_kick_template.py VAL_KITS_DIR [--transcribe build/bin/vdrum-transcribe] [--group kick|snare]
                             [--model MODEL.txt] [--tool build/bin/vdrum-dsp-run] [--cache DIR] [--jobs 2]
VAL_KITS_DIR: a render_kits.py corpus of kits no network heard (vd-val, vd-valr). Each clip is a
song: vdrum-transcribe writes its notes with the song pass and without the template
(--no-kick-template), and the offline model's candidates (vdrum-dsp-run --floor 0.3, as
tune_song_pass.py makes them, in the same cache) give each kick its strength. For each profile
(the window, which bands) and each rule (drop a kick below STRENGTH whose cosine to the song's
template is below COSINE), prints kick F at 50 ms on drums alone and on mixes, against none
dropped. The template: the median of the profiles of the song's kicks of strength 1.5 or more
(all its kicks where fewer than 4 are); songs of fewer than 8 kicks keep all.
--group snare asks the same of the snares (SNARE_PROFILES: their body and wires), over the
transcriber's notes as it ships (its kick template on).
"""
import concurrent.futures
import os
import subprocess
import sys

import numpy as np
import soundfile as sf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from tune_song_pass import ROOT, counts, f, read_notes, truth, val_clips, val_kits_args  # noqa: E402

GROUPS = {"kick": 0, "snare": 1}
SURE, MIN_KICKS, MIN_SURE = 1.5, 8, 4
# name -> (window in samples at 44.1 kHz, band edges in Hz, how many bands from the bottom)
PROFILES = {
    "46 ms, 16 of 40 log bands": (2048, np.geomspace(30, 12000, 41), 16),
    "93 ms, 12 of 40 log bands": (4096, np.geomspace(30, 12000, 41), 12),
    "93 ms, 16 of 40 log bands (shipped)": (4096, np.geomspace(30, 12000, 41), 16),
    "93 ms, 20 of 40 log bands": (4096, np.geomspace(30, 12000, 41), 20),
    "93 ms, 40 linear bands 20..400 Hz": (4096, np.linspace(20, 400, 41), 40),
    "186 ms, 16 of 40 log bands": (8192, np.geomspace(30, 12000, 41), 16),
}
SNARE_PROFILES = {
    "46 ms, all 40 log bands": (2048, np.geomspace(30, 12000, 41), 40),
    "46 ms, 40 log bands of 150 Hz..12 kHz": (2048, np.geomspace(150, 12000, 41), 40),
    "23 ms, 40 log bands of 150 Hz..12 kHz": (1024, np.geomspace(150, 12000, 41), 40),
    "93 ms, 40 log bands of 150 Hz..12 kHz": (4096, np.geomspace(150, 12000, 41), 40),
}
COSINES = [0.3, 0.4, 0.5, 0.6]
STRENGTHS = [1.0, 1.25, 1.5, 2.0, np.inf]


def profiles(x, rate, onsets_s, window, edges, used):
    """kick_template.cpp's KickProfiler: the rise of log10 band power, window after vs before."""
    freqs = np.fft.rfftfreq(window, 1 / rate)
    band = np.digitize(freqs, edges)  # band b + 1 holds edges[b] <= hz < edges[b + 1]
    hann = np.hanning(window)

    def log_power(start):
        start = max(0, start)
        seg = x[start:start + window]
        seg = np.pad(seg, (0, window - len(seg)))
        p = np.abs(np.fft.rfft(seg * hann)) ** 2
        return np.log10(1e-10 + np.bincount(band, p, minlength=len(edges) + 1)[1:len(edges)])[:used]

    out = []
    for t in onsets_s:
        at = int(t * rate)
        d = np.maximum(log_power(at) - log_power(at - window), 0)
        out.append(d / (np.linalg.norm(d) + 1e-9))
    return np.array(out)


def main():
    def extra(ap):
        ap.add_argument("--transcribe", default=os.path.join(ROOT, "build/bin/vdrum-transcribe"))
        ap.add_argument("--group", choices=sorted(GROUPS), default="kick")
    a, cache = val_kits_args(__doc__, extra)
    group = GROUPS[a.group]
    profile_set = PROFILES if a.group == "kick" else SNARE_PROFILES
    # The kicks are tuned without the kick template; anything else with the transcriber as it ships.
    notes_name, notes_flags = (".notes.tsv", ["--no-kick-template"]) if a.group == "kick" else (".shipped.tsv", [])
    jobs = [(part, ref, audio, os.path.join(cache, f"{kit}.{clip}.{part}")) for kit, clip, part, ref, audio in val_clips(a.val_kits)]

    def run(job):
        _, _, audio, base = job
        for out, cmd in ((base + ".tsv", [a.tool, audio, "--model", a.model, "--block", "4096", "--floor", "0.3",
                                          "--set", "min_interval", "5"]),
                         (base + notes_name, [a.transcribe, audio, "--tsv", "-q"] + notes_flags)):
            if not os.path.exists(out):
                subprocess.run(cmd[:2] + ([out + ".tmp"] if cmd[0] == a.tool else ["-o", out + ".tmp"]) + cmd[2:],
                               check=True, capture_output=True)
                os.rename(out + ".tmp", out)

        ref = np.sort([t for t, g in truth(job[1]) if g == group])
        hits = np.sort([t for t, g in read_notes(base + notes_name, ()) if g == group])
        cand = np.array([(t, s) for t, g, s in read_notes(base + ".tsv", (3,)) if g == group]).reshape(-1, 2)
        strength = np.array([cand[np.argmin(np.abs(cand[:, 0] - t)), 1] if len(cand) and np.min(np.abs(cand[:, 0] - t)) < 0.006
                             else 1.0 for t in hits])
        x, rate = sf.read(audio, dtype="float32", always_2d=True)
        x = x.mean(axis=1)
        cosine = {}
        for name, (window, edges, used) in profile_set.items():
            if len(hits) < MIN_KICKS:
                cosine[name] = np.ones(len(hits))
                continue
            p = profiles(x, rate, hits, int(round(window * rate / 44100)), edges, used)
            base_p = p[strength >= SURE] if np.sum(strength >= SURE) >= MIN_SURE else p
            template = np.median(base_p, axis=0)
            cosine[name] = p @ (template / (np.linalg.norm(template) + 1e-9))
        return job[0], ref, hits, strength, cosine

    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        songs = list(ex.map(run, jobs))

    for part in ("drums", "mix"):
        mine = [s for s in songs if s[0] == part]
        none = sum(counts(ref, hits) for _, ref, hits, _, _ in mine)
        print(f"{part}: {a.group} F with none dropped {f(none):.4f} ({len(mine)} clips)")
        for name in profile_set:
            cells = []
            for q in COSINES:
                for top in STRENGTHS:
                    c = sum(counts(ref, hits[~((cos[name] < q) & (s < top))]) for _, ref, hits, s, cos in mine)
                    cells.append(f"{q}/{'any' if np.isinf(top) else top} {f(c) - f(none):+.4f}")
            print(f"  {name}: cosine/strength below which a {a.group} goes, the F it gains:")
            for i in range(0, len(cells), len(STRENGTHS)):
                print("    " + "  ".join(cells[i:i + len(STRENGTHS)]))


if __name__ == "__main__":
    main()
