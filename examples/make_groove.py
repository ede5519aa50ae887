#!/usr/bin/python3
"""Writes the project's built-in example: a 16-bar groove written for vdrum.

  groove.drums.mid  the drum part alone (channel 10)
  groove.mix.mid    the same drums with bass, electric piano and a pad over them

Every General MIDI piece of the kit plays: kick, snare, closed, open and pedal hi-hat,
three toms, crash and ride. Velocities are humanised with a fixed seed, so the files
are the same on every run. Regenerate with: /usr/bin/python3 examples/make_groove.py examples
"""
import os, random, sys
import mido

BPM, TPQ = 100, 480
KICK, SNARE, HHC, HHP, HHO, TOM_HI, TOM_MID, TOM_FLOOR, CRASH, RIDE = 36, 38, 42, 44, 46, 50, 47, 43, 49, 51
rng = random.Random(20261214)


def vel(base, spread=10):
    return max(1, min(127, int(rng.gauss(base, spread / 2))))


def drum_part():
    """(tick, note, velocity) of the drums, bar by bar."""
    six = TPQ // 4  # a sixteenth
    out = []
    def at(bar, step, note, v):  # step in sixteenths
        out.append((bar * 16 * six + step * six, note, vel(v)))
    for bar in range(16):
        section = "intro" if bar < 2 else "verse" if bar < 8 else "ride" if bar < 14 else "out"
        if bar in (2, 8, 14):
            at(bar, 0, CRASH, 115)
        for s in range(0, 16, 2):
            if section in ("intro", "verse", "out"):
                if not (section == "verse" and s == 14):
                    at(bar, s, HHC, 85 if s % 4 == 0 else 62)
            else:
                at(bar, s, RIDE, 90 if s % 4 == 0 else 70)
        if section == "verse":
            at(bar, 14, HHO, 80)
        if section == "ride":
            for s in (4, 12):
                at(bar, s, HHP, 70)
        for s in (0, 10) if section != "intro" else (0, 8):
            at(bar, s, KICK, 110)
        if section in ("verse", "out") and bar % 2:
            at(bar, 7, KICK, 85)
        if section != "intro":
            for s in (4, 12):
                at(bar, s, SNARE, 105)
        if bar in (7, 13):  # fills over the last beats
            for s, note in zip(range(8, 16), (TOM_HI, TOM_HI, TOM_MID, TOM_MID, TOM_FLOOR, TOM_FLOOR, SNARE, KICK)):
                at(bar, s, note, 100)
    at(16, 0, CRASH, 120)
    at(16, 0, KICK, 115)
    return sorted(out)


def chords():
    """(tick, duration, notes) of the bass and the piano, an A minor vamp."""
    prog = [(57, [57, 60, 64]), (53, [53, 57, 60]), (48, [55, 60, 64]), (55, [55, 59, 62])]
    bar = TPQ * 4
    bass, keys = [], []
    for b in range(2, 16):
        root, chord = prog[b % 4]
        for beat in range(4):
            bass.append((b * bar + beat * TPQ, TPQ - 40, [root - 24 + (7 if beat == 2 else 0)]))
        keys.append((b * bar, TPQ * 2 - 20, chord))
        keys.append((b * bar + TPQ * 2 + TPQ // 2, TPQ + TPQ // 2 - 20, chord))
    return bass, keys


def track(name, channel, program, events):
    """events: (tick, duration, notes, velocity) -> a mido track."""
    msgs = []
    for tick, dur, notes, v in events:
        for n in notes:
            msgs.append((tick, 1, mido.Message("note_on", channel=channel, note=n, velocity=v)))
            msgs.append((tick + dur, 0, mido.Message("note_off", channel=channel, note=n, velocity=0)))
    msgs.sort(key=lambda m: (m[0], m[1]))
    t = mido.MidiTrack([mido.MetaMessage("track_name", name=name)])
    if program is not None:
        t.append(mido.Message("program_change", channel=channel, program=program))
    now = 0
    for tick, _, m in msgs:
        t.append(m.copy(time=tick - now)); now = tick
    return t


def song(with_band):
    m = mido.MidiFile(type=1, ticks_per_beat=TPQ)
    m.tracks.append(mido.MidiTrack([mido.MetaMessage("track_name", name="vdrum example groove"),
                                    mido.MetaMessage("set_tempo", tempo=mido.bpm2tempo(BPM)),
                                    mido.MetaMessage("time_signature", numerator=4, denominator=4)]))
    m.tracks.append(track("drums", 9, None, [(t, TPQ // 8, [n], v) for t, n, v in drum_part()]))
    if with_band:
        bass, keys = chords()
        m.tracks.append(track("bass", 0, 33, [(t, d, n, vel(96)) for t, d, n in bass]))
        m.tracks.append(track("piano", 1, 4, [(t, d, n, vel(80)) for t, d, n in keys]))
        m.tracks.append(track("pad", 2, 89, [(t, d * 2, [n[0] + 12], 60) for t, d, n in keys[::2]]))
    return m


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    song(False).save(os.path.join(out, "groove.drums.mid"))
    song(True).save(os.path.join(out, "groove.mix.mid"))
