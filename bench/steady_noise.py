#!/usr/bin/python3
"""How often the detector names a drum inside steady white noise.

usage: bench/steady_noise.py [--transcribe build/bin/vdrum-transcribe] [--bursts 200] [--seed 1]
                             [-- vdrum-transcribe options: --model M, --live, --no-song-pass...]
Writes bursts of 300 ms of white noise in silence (0.8 s apart, the same noise in both channels),
`--bursts` at each of two levels (-14 and -34 dBFS), runs vdrum-transcribe on them with each
preset, and counts the notes of the steady part: from 60 ms after a burst begins (the attack may
be a hit; the network's context is full of noise by 93 ms) to 60 ms after it ends. Printed per
level and preset, with the notes by number. None is right; the plugin's test holds its own 200
bursts to 10 ("input: steady noise inside a burst seldom retriggers notes").
"""
import argparse
import collections
import os
import subprocess
import sys
import tempfile

import numpy as np
import soundfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RATE = 44100
BURST_S, PERIOD_S, FIRST_S = 0.3, 0.8, 0.5
ATTACK_S, TAIL_S = 0.06, 0.06
LEVELS_RMS = (0.2, 0.02)  # -14 and -34 dBFS


def write_bursts(path, bursts, rms, seed):
    rng = np.random.default_rng(seed)
    audio = np.zeros((int(RATE * (FIRST_S + PERIOD_S * bursts)), 2), np.float32)
    n = int(RATE * BURST_S)
    for b in range(bursts):
        i = int(RATE * (FIRST_S + b * PERIOD_S))
        audio[i:i + n] = rng.normal(0.0, rms, (n, 1))
    soundfile.write(path, audio, RATE, subtype="PCM_24")


def steady_notes(tsv):
    """Note numbers of the notes in the steady part of a burst."""
    out = []
    for line in open(tsv):
        f = line.split("\t")
        if len(f) < 2:
            continue
        into = (float(f[0]) - FIRST_S) % PERIOD_S
        if float(f[0]) >= FIRST_S and ATTACK_S < into <= BURST_S + TAIL_S:
            out.append(int(f[1]))
    return out


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--transcribe", default=os.path.join(ROOT, "build", "bin", "vdrum-transcribe"))
    ap.add_argument("--bursts", type=int, default=200, help="bursts at each level")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    if a.bursts < 1:
        sys.exit("steady_noise: --bursts must be 1 or more")
    with tempfile.TemporaryDirectory() as tmp:
        print(f"notes in the steady part of {a.bursts} bursts, vdrum-transcribe {' '.join(extra)}")
        for li, rms in enumerate(LEVELS_RMS):
            audio = os.path.join(tmp, f"noise_{li}.flac")
            write_bursts(audio, a.bursts, rms, a.seed + li)
            for preset in ("drum_bus", "full_mix"):
                tsv = os.path.join(tmp, "notes.tsv")
                subprocess.run([a.transcribe, audio, "--tsv", "-q", "--preset", preset, "-o", tsv, *extra], check=True)
                notes = steady_notes(tsv)
                by_note = dict(sorted(collections.Counter(notes).items()))
                print(f"  {20 * np.log10(rms):.0f} dBFS {preset:9s} {len(notes):4d}  {by_note}")


if __name__ == "__main__":
    main()
