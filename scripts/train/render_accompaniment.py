#!/usr/bin/python3
"""The development songs' accompaniments alone, with no drum struck: train.py --negatives.

usage: render_accompaniment.py OUT_DIR [--seed 37]
Each dev song's other instruments (every channel but 10), rendered with each dev soundfont
(FluidR3 and TimGM6mb) and scaled to a random peak from -12 to -1 dBFS: OUT_DIR/acc_SF_SONG.flac,
with an empty OUT_DIR/acc_SF_SONG.tsv (not one hit). A piano's or a guitar's attack that the
networks name a drum is a false note wherever the song has no drum there.
"""
import argparse
import json
import os
import tempfile

import numpy as np
import soundfile as sf

import render_corpus as rc

HERE = os.path.dirname(os.path.abspath(__file__))
SOUNDFONTS = ("FluidR3", "TimGM6mb")  # the dev kits that are soundfonts


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--seed", type=int, default=37)
    a = ap.parse_args()
    split = json.load(open(os.path.join(HERE, "dev-split.json")))
    if any(s not in split["kits"] for s in SOUNDFONTS):
        raise SystemExit("render_accompaniment.py: a soundfont here is not a dev kit")
    os.makedirs(a.out, exist_ok=True)
    rng = np.random.default_rng(a.seed)
    for song in split["songs"]:
        for font in SOUNDFONTS:
            peak_db = rng.uniform(-12.0, -1.0)  # drawn for every file, done or not: the same levels on a rerun
            name = os.path.join(a.out, f"acc_{font}_{song}")
            if os.path.exists(name + ".tsv"):
                continue
            with tempfile.TemporaryDirectory() as tmp:
                _, parts = rc.split_midi(os.path.join(rc.SONGS, song + ".mid"), tmp)
                acc = rc.fluid(rc.SF2[font], parts["acc"], os.path.join(tmp, "a.wav"))
            peak = np.abs(acc).max()
            if peak < 1e-6:
                continue  # a song with drums only
            sf.write(name + ".flac", acc * (10 ** (peak_db / 20) / peak), rc.SR, subtype="PCM_16")
            open(name + ".tsv", "w").close()
            print(font, song, flush=True)


if __name__ == "__main__":
    main()
