#!/usr/bin/python3
"""Mix a rendered corpus again over accompaniments unlike the ones it was rendered with.

usage: remix_accompaniment.py SRC DST [--variants N] [--seed S] [--kits A,B,...] [--bass-lines N]

Every accompaniment of the training renders is a dev song's non-drum part played by FluidR3,
so a network learns to ignore those 14 songs' very sounds, and unseen songs' guitars, bass and
keys still turn into drum notes. A variant here is a dev song's non-drum part with each channel
given another General MIDI program (half the time from the same family, so a bass stays a
bass), the whole part transposed, rendered with FluidR3: material we make ourselves.
DST gets SRC's layout (KIT/NAME.{drums,mix}.flac, NAME.tsv, kits.json); the drums and labels
are linked, and each mix is the drums over a random stretch of a random variant, at the level
the accompaniment had in SRC's mix (mix - drums), so the levels a corpus was made with stand;
or, for --buried-share of them, far louder than the drums: the dev songs rendered by a
soundfont have their accompaniment 3 to 23 dB over the drums (median 12), the augmented kits'
mixes at most 8.

With --bass-lines N the mix keeps SRC's accompaniment and gets a bass line on top instead: N
lines of random plucked notes (GM basses 32..39, E1..E3, on a 16th grid at 70..170 BPM,
staccato to legato), played by FluidR3 or TimGM6mb, --bass-db above the drums; DST then holds
only the mixes (SRC has the drums). Unseen songs' bass plucks are what the live model reads as
toms on mixes (scripts/train/README.md).
"""
import argparse
import glob
import json
import os
import shutil
import sys
import tempfile

import mido
import numpy as np
import soundfile as sf

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_corpus as rc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
MELODIC_PROGRAMS = 112  # 112..127 are GM's percussive and sound-effect programs: drum-like
MAX_PEAK = 0.99
VARIANT_GAIN = 0.15  # fluidsynth's; other programs can be far louder than the song's own


def variant_midi(src, dst, rng):
    """Write SRC (a song's non-drum part) with new programs and one transposition to DST."""
    m = mido.MidiFile(src)
    programs = {}
    for ch in range(16):
        if rng.random() < 0.5:
            programs[ch] = int(rng.integers(MELODIC_PROGRAMS))
        else:  # same family: a bass stays a bass, so the register stays plausible
            programs[ch] = -1
    family_pick = rng.integers(8, size=16)
    shift = int(rng.integers(-5, 7))

    def program_for(ch, old):
        return programs[ch] if programs[ch] >= 0 else min(MELODIC_PROGRAMS - 1, old // 8 * 8 + int(family_pick[ch]))

    out = mido.MidiFile(type=m.type, ticks_per_beat=m.ticks_per_beat)
    for tr in m.tracks:
        nt = mido.MidiTrack()
        for msg in tr:
            if msg.type == "program_change":
                msg = msg.copy(program=program_for(msg.channel, msg.program))
            elif msg.type in ("note_on", "note_off"):
                msg = msg.copy(note=int(np.clip(msg.note + shift, 0, 127)))
            nt.append(msg)
        out.tracks.append(nt)
    # A channel that never changes program plays piano (program 0): give it one too.
    first = mido.MidiTrack([mido.Message("program_change", channel=ch, program=program_for(ch, 0), time=0)
                            for ch in range(16) if ch != 9])
    if out.type == 0:
        out.tracks[0] = mido.MidiTrack(list(first) + list(out.tracks[0]))
    else:
        out.tracks.insert(0, first)
    out.save(dst)


def variants(songs, cache_dir, per_song, seed):
    """[float32 [frames, 2]] of per_song variants of each dev song's accompaniment."""
    os.makedirs(cache_dir, exist_ok=True)
    out = []
    for si, song in enumerate(songs):
        for v in range(per_song):
            cache = os.path.join(cache_dir, f"accvar_{song}_s{seed}_{v}.npy")
            if not os.path.exists(cache):
                rng = np.random.default_rng([seed, si, v])
                with tempfile.TemporaryDirectory() as tmp:
                    _, parts = rc.split_midi(os.path.join(rc.SONGS, song + ".mid"), tmp)
                    var = os.path.join(tmp, "v.mid")
                    variant_midi(parts["acc"], var, rng)
                    np.save(cache, rc.fluid(rc.SF2["FluidR3"], var, os.path.join(tmp, "v.wav"), VARIANT_GAIN))
            out.append(np.load(cache, mmap_mode="r"))
    return out


BASS_PROGRAMS = range(32, 40)
BASS_NOTES = (28, 52)  # E1..E3
BASS_LINE_S = 90


def bass_line_midi(dst, rng):
    """A random bass line, the way bass parts move: mostly one root, octave and fifth jumps,
    rests, repeated notes; one program and one tempo per line."""
    bpm = float(rng.uniform(70, 170))
    step_s = 60.0 / bpm / 4
    tpb = 480
    step_ticks = tpb // 4
    m = mido.MidiFile(type=0, ticks_per_beat=tpb)
    tr = mido.MidiTrack()
    m.tracks.append(tr)
    tr.append(mido.MetaMessage("set_tempo", tempo=int(60e6 / bpm), time=0))
    tr.append(mido.Message("program_change", channel=0, program=int(rng.choice(BASS_PROGRAMS)), time=0))
    root = int(rng.integers(BASS_NOTES[0], BASS_NOTES[1] - 12))
    density = float(rng.uniform(0.25, 0.8))
    pending = 0  # ticks since the last event
    for step in range(int(BASS_LINE_S / step_s)):
        if step % 16 == 0 and rng.random() < 0.4:
            root = int(np.clip(root + rng.choice([-7, -5, -2, 2, 5, 7]), BASS_NOTES[0], BASS_NOTES[1] - 12))
        if rng.random() >= density:
            pending += step_ticks
            continue
        note = root + int(rng.choice([0, 0, 0, 0, 12, 7, 5, 3, 10]))
        length = max(20, int(step_ticks * rng.uniform(0.2, 1.0)))
        tr.append(mido.Message("note_on", channel=0, note=note, velocity=int(rng.integers(50, 128)), time=pending))
        tr.append(mido.Message("note_off", channel=0, note=note, velocity=0, time=length))
        pending = step_ticks - length
    m.save(dst)


def bass_lines(cache_dir, count, seed):
    """[float32 [frames, 2]] of count random bass lines (bass_line_midi), rendered once."""
    os.makedirs(cache_dir, exist_ok=True)
    out = []
    for i in range(count):
        cache = os.path.join(cache_dir, f"bass_s{seed}_{i}.npy")
        if not os.path.exists(cache):
            rng = np.random.default_rng([seed, 7, i])
            sf2 = rc.SF2["FluidR3" if i % 2 == 0 else "TimGM6mb"]
            with tempfile.TemporaryDirectory() as tmp:
                bass_line_midi(os.path.join(tmp, "b.mid"), rng)
                np.save(cache, rc.fluid(sf2, os.path.join(tmp, "b.mid"), os.path.join(tmp, "b.wav"), VARIANT_GAIN))
        out.append(np.load(cache, mmap_mode="r"))
    return out


def rms(x):
    return float(np.sqrt(np.mean(np.square(x, dtype=np.float64)) + 1e-12))


def limited(x):
    """x scaled down to a peak of MAX_PEAK if it goes over."""
    peak = float(np.abs(x).max(initial=0.0))
    return x * (MAX_PEAK / peak) if peak > MAX_PEAK else x


def stretch(x, start, frames):
    """frames of x from frame start, padded with silence where x ends."""
    a = np.array(x[start:start + frames], dtype=np.float32)
    return np.pad(a, ((0, frames - len(a)), (0, 0)))


def remix(drums, mix, acc, start, over_drums_db=None):
    """The drums over acc from frame start, at the level mix - drums had (or over_drums_db
    above the drums); peak at most MAX_PEAK."""
    a = stretch(acc, start, len(drums))
    target = rms(mix - drums) if over_drums_db is None else rms(drums) * 10 ** (over_drums_db / 20)
    return limited(drums + a * (target / rms(a)))


def with_bass(drums, mix, bass, start, over_drums_db):
    """mix with bass from frame start over_drums_db above the drums; peak at most MAX_PEAK."""
    b = stretch(bass, start, len(drums))
    return limited(mix + b * (rms(drums) * 10 ** (over_drums_db / 20) / rms(b)))


def pick_stretch(accs, songs, name, per_song, rng, min_rms=1e-3):
    """(variant, start frame): a dev song's own clip gets one of its own variants from the
    start, in time with its drums; any other clip a random stretch that is not silence."""
    if name in songs:
        return accs[songs.index(name) * per_song + int(rng.integers(per_song))], 0
    for _ in range(8):
        acc = accs[int(rng.integers(len(accs)))]
        start = int(rng.integers(0, max(1, len(acc) // 2)))
        if rms(acc[start:start + rc.SR * 5]) > min_rms:
            break
    return acc, start


def link(src, dst):
    if not os.path.lexists(dst):
        os.symlink(os.path.abspath(src), dst)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("src")
    ap.add_argument("dst")
    ap.add_argument("--variants", type=int, default=3, help="variants per dev song")
    ap.add_argument("--seed", type=int, default=23)
    ap.add_argument("--kits", default=None, help="comma-separated kits of SRC (default: all)")
    ap.add_argument("--buried-share", type=float, default=0.0,
                    help="share of mixes whose accompaniment is drawn from --buried-db above the drums")
    ap.add_argument("--buried-db", type=float, nargs=2, default=(8.0, 22.0), metavar=("LO", "HI"))
    ap.add_argument("--bass-lines", type=int, default=0,
                    help="keep SRC's accompaniment and add one of N random bass lines to every mix")
    ap.add_argument("--bass-db", type=float, nargs=2, default=(-9.0, 3.0), metavar=("LO", "HI"),
                    help="the bass line's level over the drums (RMS)")
    a = ap.parse_args()
    split = json.load(open(os.path.join(HERE, "dev-split.json")))
    if a.bass_lines:
        basses = bass_lines(a.dst, a.bass_lines, a.seed)
    else:
        accs = variants(split["songs"], a.dst, a.variants, a.seed)
    os.makedirs(a.dst, exist_ok=True)
    if os.path.exists(os.path.join(a.src, "kits.json")):
        shutil.copy(os.path.join(a.src, "kits.json"), os.path.join(a.dst, "kits.json"))
    kits = a.kits.split(",") if a.kits else sorted(d for d in os.listdir(a.src) if os.path.isdir(os.path.join(a.src, d)))
    rng = np.random.default_rng(a.seed)
    for kit in kits:
        os.makedirs(os.path.join(a.dst, kit), exist_ok=True)
        for tsv in sorted(glob.glob(os.path.join(a.src, kit, "*.tsv"))):
            name = os.path.basename(tsv)[:-4]
            if a.bass_lines:
                bass = basses[int(rng.integers(len(basses)))]
                start = int(rng.integers(0, max(1, len(bass) // 2)))
            else:
                acc, start = pick_stretch(accs, split["songs"], name, a.variants, rng)
            out_mix = os.path.join(a.dst, kit, name + ".mix.flac")
            if os.path.exists(out_mix):
                continue
            drums, sr = sf.read(os.path.join(a.src, kit, name + ".drums.flac"), dtype="float32", always_2d=True)
            mix, _ = sf.read(os.path.join(a.src, kit, name + ".mix.flac"), dtype="float32", always_2d=True)
            n = min(len(drums), len(mix))
            link(tsv, os.path.join(a.dst, kit, name + ".tsv"))
            if a.bass_lines:  # a bass line's corpus is only its mixes: SRC has the drums already
                out = with_bass(drums[:n], mix[:n], bass, start, float(rng.uniform(*a.bass_db)))
            else:
                link(os.path.join(a.src, kit, name + ".drums.flac"), os.path.join(a.dst, kit, name + ".drums.flac"))
                level = float(rng.uniform(*a.buried_db)) if rng.random() < a.buried_share else None
                out = remix(drums[:n], mix[:n], acc, start, level)
            sf.write(out_mix + ".part.flac", out, sr, subtype="PCM_16")
            os.replace(out_mix + ".part.flac", out_mix)
        print(kit, "remixed", flush=True)


if __name__ == "__main__":
    main()
