#!/usr/bin/python3
"""Render drum patterns we write ourselves with the development kits, for training.

Random grooves (kick, snare with ghost notes, closed/open/pedal hi-hat or ride), tom
fills, crashes, flams and simultaneous hits, random tempo, velocity and micro-timing;
each also mixed with a stretch of a dev song's accompaniment at a random level.
Same layout as the corpus: OUT/KIT/pat_NNN.{drums,mix}.flac and pat_NNN.tsv.

usage: render_patterns.py OUT [--per-kit N] [--seed S]
Only dev-split kits and songs are used.
"""
import json
import os
import sys
import tempfile

import mido
import numpy as np
import soundfile as sf

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_corpus as rc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SR = rc.SR


HAT_MODES = ["closed8", "closed16", "open", "ride", "pedal"]


def pattern(rng, ride_share=None):
    """[(time_s, note, velocity)] of a random song-like drum part, about 25 s. With ride_share,
    that share of its grooves keep time on a ride (one of the two ride notes, 51 or 59, per
    part) instead of one in five on 51."""
    def groove():
        if ride_share is None:
            return rng.choice(HAT_MODES)
        return "ride" if rng.random() < ride_share else rng.choice([m for m in HAT_MODES if m != "ride"])

    bpm = rng.uniform(70, 190)
    six = 60.0 / bpm / 4
    bars = int(np.clip(25.0 / (16 * six), 4, 24))
    swing = rng.uniform(0, 0.25) * six if rng.random() < 0.3 else 0.0
    notes = []
    hat_mode = groove()
    ride_note = 51 if ride_share is None or rng.random() < 0.5 else 59
    kick_p = rng.uniform(0.1, 0.4)
    ghost_p = rng.uniform(0.0, 0.25)
    for bar in range(bars):
        fill = bar % 4 == 3 and rng.random() < 0.6
        if bar % 4 == 0 and rng.random() < 0.7:
            notes.append((bar * 16, rng.choice([49, 57, 55, 52], p=[0.6, 0.2, 0.1, 0.1]), rng.integers(90, 128)))
        if bar % 8 == 0 and rng.random() < 0.3:
            hat_mode = groove()
        for s in range(16):
            pos = bar * 16 + s
            if fill and s >= 8:
                if rng.random() < 0.8:
                    tom = [50, 48, 47, 45, 43, 41][min(5, (s - 8) * 6 // 8 + rng.integers(-1, 2))]
                    notes.append((pos, tom, rng.integers(60, 128)))
                if rng.random() < 0.2:
                    notes.append((pos, 38, rng.integers(60, 128)))
                if s == 15 and rng.random() < 0.5:
                    notes.append((pos + 1, 49, rng.integers(100, 128)))
                    notes.append((pos + 1, 36, rng.integers(90, 128)))
                continue
            if s in (0, 8) or rng.random() < kick_p * (1.5 if s % 2 == 0 else 0.5):
                notes.append((pos, rng.choice([36, 35], p=[0.8, 0.2]), rng.integers(50, 128)))
            if s in (4, 12):
                notes.append((pos, rng.choice([38, 40, 37], p=[0.75, 0.15, 0.1]), rng.integers(70, 128)))
            elif rng.random() < ghost_p:
                notes.append((pos, 38, rng.integers(20, 60)))
            if hat_mode == "closed8" and s % 2 == 0 or hat_mode == "closed16":
                n = 46 if rng.random() < 0.08 else 42
                notes.append((pos, n, rng.integers(30, 120)))
            elif hat_mode == "open" and s % 2 == 0:
                notes.append((pos, 46 if s % 4 == 2 else 42, rng.integers(50, 120)))
            elif hat_mode == "ride" and s % 2 == 0:
                notes.append((pos, 53 if rng.random() < 0.1 else ride_note, rng.integers(50, 120)))
                if s % 8 == 4:
                    notes.append((pos, 44, rng.integers(40, 100)))
            elif hat_mode == "pedal" and s % 4 == 2:
                notes.append((pos, 44, rng.integers(40, 110)))
        if rng.random() < 0.15:  # a flam
            notes.append((bar * 16 + 12 - 0.15, 38, rng.integers(20, 60)))
    out = []
    for pos, note, vel in notes:
        t = pos * six + (swing if int(pos) % 2 == 1 else 0.0) + rng.normal(0, 0.004)
        out.append((max(0.0, float(t) + 0.2), int(note), int(vel)))
    out.sort()
    return out


def render_sf2(sf2, notes, tmp):
    mid = mido.MidiFile(ticks_per_beat=960)
    tr = mido.MidiTrack()
    mid.tracks.append(tr)
    tr.append(mido.MetaMessage("set_tempo", tempo=500000, time=0))  # 1920 ticks per second
    events = []
    for t, n, v in notes:
        events.append((t, 1, n, v))
        events.append((t + 0.1, 0, n, 0))
    events.sort()
    now = 0
    for t, on, n, v in events:
        tick = int(round(t * 1920))
        tr.append(mido.Message("note_on" if on else "note_off", channel=9, note=n, velocity=v, time=tick - now))
        now = tick
    path = os.path.join(tmp, "p.mid")
    mid.save(path)
    return rc.fluid(sf2, path, os.path.join(tmp, "p.wav"))


def write_clip(d, name, drums, acc, start, notes, rng, mix_db):
    """NAME.drums.flac, NAME.mix.flac (drums over acc from frame start, at a level drawn
    from mix_db relative to the drums) and NAME.tsv, both files at one random gain."""
    a = np.array(acc[start:start + len(drums)], dtype=np.float32)
    a = np.pad(a, ((0, len(drums) - len(a)), (0, 0)))
    rd = np.sqrt(np.mean(drums ** 2) + 1e-12)
    ra = np.sqrt(np.mean(a ** 2) + 1e-12)
    mix = drums + a * (rd / ra) * 10 ** (rng.uniform(*mix_db) / 20)
    g = 0.89 / max(np.abs(mix).max(), np.abs(drums).max(), 1e-6) * 10 ** (rng.uniform(-12, 0) / 20)
    sf.write(os.path.join(d, name + ".drums.flac"), drums * g, SR, subtype="PCM_16")
    sf.write(os.path.join(d, name + ".mix.flac"), mix * g, SR, subtype="PCM_16")
    with open(os.path.join(d, name + ".tsv"), "w") as f:
        for t, note, vel in notes:
            f.write(f"{t:.6f}\t{note}\t{vel}\t{rc.CLASS.get(note, 'other')}\n")


def accompaniments(songs, tmp_root):
    """Each dev song's non-drum part, rendered once with FluidR3."""
    out = []
    for song in songs:
        cache = os.path.join(tmp_root, f"acc_{song}.npy")
        if not os.path.exists(cache):
            with tempfile.TemporaryDirectory() as tmp:
                _, parts = rc.split_midi(os.path.join(rc.SONGS, song + ".mid"), tmp)
                np.save(cache, rc.fluid(rc.SF2["FluidR3"], parts["acc"], os.path.join(tmp, "a.wav")))
        out.append(np.load(cache, mmap_mode="r"))
    return out


def main():
    out = sys.argv[1]
    per_kit = int(sys.argv[sys.argv.index("--per-kit") + 1]) if "--per-kit" in sys.argv else 10
    seed = int(sys.argv[sys.argv.index("--seed") + 1]) if "--seed" in sys.argv else 5
    split = json.load(open(os.path.join(HERE, "dev-split.json")))
    os.makedirs(out, exist_ok=True)
    accs = accompaniments(split["songs"], out)
    for ki, kit in enumerate(split["kits"]):
        d = os.path.join(out, kit)
        os.makedirs(d, exist_ok=True)
        for i in range(per_kit):
            name = f"pat_{i:03d}"
            if os.path.exists(os.path.join(d, name + ".tsv")):
                continue
            rng = np.random.default_rng(seed * 100003 + ki * 1009 + i)
            notes = pattern(rng)
            length = notes[-1][0] + 1.0
            with tempfile.TemporaryDirectory() as tmp:
                if kit in rc.SF2:
                    drums = render_sf2(rc.SF2[kit], notes, tmp)
                else:
                    drums = rc.h2kit(kit).render(notes, length)
            drums = drums[: int((length + 1.0) * SR)]
            acc = accs[int(rng.integers(len(accs)))]
            start = int(rng.integers(0, max(1, len(acc) - len(drums))))
            write_clip(d, name, drums, acc, start, notes, rng, (-6, 6))
            print(kit, name, flush=True)


if __name__ == "__main__":
    main()
