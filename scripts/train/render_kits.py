#!/usr/bin/python3
"""Render training material with many drum kits made from the seven development kits.

Seven kits are too few for a network to learn what a kick is rather than what these seven
kicks sound like. Each kit rendered here is new: every piece (kick, snare, hi-hat, toms,
crash, ride) comes from a random development kit or from a small synthesiser, and is
re-pitched, equalised, shortened and re-levelled at random; the whole kit may get a room
and some saturation. It plays our own patterns (render_patterns.pattern) and stretches of
the development songs' drum parts, alone and over the songs' accompaniment.

Layout as the corpus: OUT/aug_NNN/CLIP.{drums,mix}.flac, CLIP.tsv, and OUT/kits.json
with each kit's recipe (source kit per piece, and the one development kit it never uses).

usage: render_kits.py OUT --kits N [--exclude KIT] [--first I] [--seed S] [--fills] [--rides]
                      [--wide [--hybrids] [--wide-metals]] [--hand-percussion]
--fills adds a third clip per kit: tom grooves, fills and cymbal accents (fill_pattern).
--rides keeps time on a ride (51 or 59) in half of the pattern clips' grooves, not one in five.
--no-noise leaves out the steady noise bursts laid over a third of the pattern clips.
--normalise-levels brings every piece of every source kit to one peak level first.
--wide makes kits further from the dev kits: membranes (snares, toms) from a modal synthesiser
  (a circular membrane's modes, a pitch glide, snare wires, a stick), dev pieces layered with
  synthesised ones, re-pitched by up to 6 semitones.
--hybrids (with --wide) crosses most dev snares with another dev kit's: one's body under the
  other's wires, split at 500 Hz to 3 kHz (hybrid).
--wide-metals (with --wide) draws the hi-hats, crashes and rides as --wide draws snares and toms
  (synthesised, layered or a dev piece), the synthesised ones over wider ranges (wide_metal_params).
--hand-percussion gives each kit hand percussion too (tambourine, cowbell, congas, bongos,
  timbales, agogos, shakers, claves, wood blocks, cuicas, triangles, hand claps: HAND_NOTES), one
  dev soundfont's re-pitched and equalised: a song excerpt's own such notes sound, and most pattern
  and fill clips get a part of them on and between the drums' hits. They are no drum: the truth
  writes them 'other'.
--exclude keeps one development kit out of every kit made (for leave-one-kit-out folds).
Only dev-split kits and songs are used.
"""
import json
import os
import pickle
import sys
import tempfile

import mido
import numpy as np
import scipy.signal as sig
import soundfile as sf

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kit_playable  # noqa: E402
import render_corpus as rc  # noqa: E402
import render_patterns as rp  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SR = rc.SR
ROLES = kit_playable.ROLE_NOTES
NOTES = sorted(n for ns in ROLES.values() for n in ns)
SF2_VELS = [35, 70, 100, 127]


def trim(x, floor_db=-70.0):
    """Cut the silent tail of a one-shot (and keep it short: 4 s at most)."""
    a = np.abs(x).max(1)
    thr = a.max() * 10 ** (floor_db / 20)
    idx = np.nonzero(a > thr)[0]
    end = min(len(x), (idx[-1] + 1 if len(idx) else 1), 4 * SR)
    return np.ascontiguousarray(x[:end], dtype=np.float32)


def sf2_bank(sf2, notes=NOTES):
    """{note: [(vel_lo, vel_hi, audio)]}: one-shots rendered by fluidsynth, 4 velocities."""
    mid = mido.MidiFile(ticks_per_beat=960)
    tr = mido.MidiTrack()
    mid.tracks.append(tr)
    tr.append(mido.MetaMessage("set_tempo", tempo=500000, time=0))
    slots = [(n, v) for n in notes for v in SF2_VELS]
    now = 0
    for k, (n, v) in enumerate(slots):
        on = k * 4 * 1920
        tr.append(mido.Message("note_on", channel=9, note=n, velocity=v, time=on - now))
        tr.append(mido.Message("note_off", channel=9, note=n, velocity=0, time=192))
        now = on + 192
    with tempfile.TemporaryDirectory() as tmp:
        mid.save(os.path.join(tmp, "s.mid"))
        x = rc.fluid(sf2, os.path.join(tmp, "s.mid"), os.path.join(tmp, "s.wav"))
    bank = {}
    for k, (n, v) in enumerate(slots):
        seg = x[k * 4 * SR:(k + 1) * 4 * SR]
        if len(seg) == 0 or np.abs(seg).max() < 1e-4:
            continue
        lo = 0.0 if v == SF2_VELS[0] else (SF2_VELS[SF2_VELS.index(v) - 1] + 1) / 127
        # fluidsynth already scaled the level by velocity: undo it, the renderer applies it.
        bank.setdefault(n, []).append((lo, v / 127, trim(seg) / (v / 127)))
    return bank


def h2_bank(name, rng, max_layers=4):
    kit = rc.H2Kit(name)
    bank = {}
    for n in NOTES:
        v = kit.inst.get(n)
        if v is None:
            continue
        layers, pan, vol = v
        if len(layers) > max_layers:  # keep a spread of velocity layers
            idx = np.linspace(0, len(layers) - 1, max_layers).round().astype(int)
            layers = [layers[i] for i in idx]
            edges = [0.0] + [(layers[i][1] + layers[i + 1][0]) / 2 for i in range(len(layers) - 1)] + [1.0]
            layers = [(edges[i], edges[i + 1], l[2], l[3]) for i, l in enumerate(layers)]
        bank[n] = [(lo, hi, trim(x * (g * vol) * pan)) for lo, hi, g, x in layers]
    return bank


def normalise_levels(src_banks, peak=0.5):
    """Each piece's loudest layer peaks at `peak`, its softer layers keep their ratio to it:
    the soundfonts' one-shots come out of fluidsynth about 14 dB below the Hydrogen kits'."""
    for bank in src_banks.values():
        for note, layers in bank.items():
            top = max(float(np.abs(x).max()) for _, _, x in layers) + 1e-9
            bank[note] = [(lo, hi, x * (peak / top)) for lo, hi, x in layers]
    return src_banks


def banks(dev_kits, cache):
    path = os.path.join(cache, "banks.pkl")
    if os.path.exists(path):
        return pickle.load(open(path, "rb"))
    rng = np.random.default_rng(0)
    out = {k: (sf2_bank(rc.SF2[k]) if k in rc.SF2 else h2_bank(k, rng)) for k in dev_kits}
    pickle.dump(out, open(path, "wb"))
    return out


# --- a small synthesiser: one more "kit" with endless variety -----------------------------

def _env(t, tau):
    return np.exp(-t / tau)


def _noise(rng, n):
    return rng.standard_normal(n).astype(np.float32)


def _band(x, lo, hi):
    sos = sig.butter(2, [lo / (SR / 2), min(hi, SR * 0.45) / (SR / 2)], "bandpass", output="sos")
    return sig.sosfilt(sos, x).astype(np.float32)


def synth_piece(role, note, rng, p):
    """One mono one-shot for note, from the role's random parameters p."""
    if role == "kick":
        t = np.arange(int(0.8 * SR)) / SR
        f = p["f1"] + (p["f0"] - p["f1"]) * _env(t, p["tf"])
        x = np.sin(2 * np.pi * np.cumsum(f) / SR) * _env(t, p["ta"])
        x += p["click"] * _band(_noise(rng, len(t)), 1500, 9000) * _env(t, 0.004)
    elif role == "toms":
        t = np.arange(int(1.2 * SR)) / SR
        k = ROLES["toms"].index(note)
        f0 = p["f"] * 2 ** (k * p["step"] / 12)
        f = f0 * (1 + 0.5 * _env(t, 0.03))
        x = np.sin(2 * np.pi * np.cumsum(f) / SR) * _env(t, p["ta"])
        x += 0.2 * _band(_noise(rng, len(t)), 300, 5000) * _env(t, 0.01)
    elif role == "snare":
        t = np.arange(int(0.7 * SR)) / SR
        tone = np.sin(2 * np.pi * p["f"] * t) * _env(t, p["tt"])
        noise = _band(_noise(rng, len(t)), p["lo"], p["hi"]) * _env(t, p["tn"])
        x = tone + p["mix"] * noise / (np.abs(noise).max() + 1e-9)
        if note == 37:  # side stick: a short knock
            x = _band(_noise(rng, len(t)), 800, 6000) * _env(t, 0.008) + 0.5 * np.sin(2 * np.pi * 2 * p["f"] * t) * _env(t, 0.02)
    elif role == "hihat":
        tau = {42: p["tc"], 44: p["tc"] * 0.7, 46: p["to"]}[note]
        t = np.arange(int(min(2.5, 6 * tau + 0.05) * SR)) / SR
        metal = sum(np.sign(np.sin(2 * np.pi * f * t)) for f in p["partials"])
        x = _band(metal + p.get("noise", 3.0) * _noise(rng, len(t)), p["lo"], 16000) * _env(t, tau)
        if note == 44:
            x *= 0.5
    else:  # crash / ride: inharmonic partials and noise
        t = np.arange(int(3.0 * SR)) / SR
        parts = sum(np.sin(2 * np.pi * f * t + rng.uniform(0, 6.3)) * _env(t, p["tp"] * rng.uniform(0.5, 1.5))
                    for f in p["partials"])
        noise = _band(_noise(rng, len(t)), p["lo"], 16000) * _env(t, p["tn"])
        bell = 2.0 if note in (53,) else 1.0
        x = bell * p["pmix"] * parts / len(p["partials"]) + noise
        x *= 1 - _env(t, 0.002)
    x = x.astype(np.float32)
    return x / (np.abs(x).max() + 1e-9)


# A circular membrane's first modes, as ratios to its fundamental (zeros of the Bessel functions).
MEMBRANE_RATIOS = (1.0, 1.594, 2.136, 2.296, 2.653, 2.918)


def membrane(t, p, rng):
    """The modes of a struck head: each decays faster than the one below, all glide down
    from a pitch the strike raised."""
    glide = 1 + p["glide"] * _env(t, p["tg"])
    x = np.zeros(len(t))
    for k in range(p["modes"]):
        f = p["f"] * MEMBRANE_RATIOS[k] * glide
        x += p["amps"][k] * np.sin(2 * np.pi * np.cumsum(f) / SR + rng.uniform(0, 6.3)) * _env(t, p["tt"] / (1 + 0.7 * k))
    return x


def wide_synth_piece(role, note, rng, p):
    """Snares and toms of --wide kits: a membrane and what else sounds with it (the side stick
    and the other roles as synth_piece makes them)."""
    if role == "snare" and note != 37:
        t = np.arange(int(0.8 * SR)) / SR
        head = membrane(t, p, rng)
        d = int(p["wire_delay_s"] * SR)  # the wires answer the bottom head a moment later
        wires = np.zeros(len(t))
        wires[d:] = _band(_noise(rng, len(t) - d), p["lo"], p["hi"]) * _env(t[: len(t) - d], p["tn"]) * (1 - _env(t[: len(t) - d], 0.001))
        x = head / (np.abs(head).max() + 1e-9) + p["mix"] * wires / (np.abs(wires).max() + 1e-9)
        if p["ring"]:
            x += p["ring"] * np.sin(2 * np.pi * p["ring_f"] * t) * _env(t, p["ring_tau"])
    elif role == "toms":
        t = np.arange(int(1.4 * SR)) / SR
        q = dict(p, f=p["f"] * 2 ** (ROLES["toms"].index(note) * p["step"] / 12))
        x = membrane(t, q, rng)
        x = x / (np.abs(x).max() + 1e-9)
    else:
        return synth_piece(role, note, rng, p)
    x = x + p["stick"] * _band(_noise(rng, len(t)), 1500, 12000) * _env(t, 0.002)
    x = x.astype(np.float32)
    return x / (np.abs(x).max() + 1e-9)


def log_uniform(rng, lo, hi):
    """A draw between lo and hi, uniform in the logarithm (pitches, times, levels)."""
    return float(np.exp(rng.uniform(np.log(lo), np.log(hi))))


def wide_synth_params(role, rng):
    u = rng.uniform
    logu = lambda lo, hi: log_uniform(rng, lo, hi)  # noqa: E731
    if role == "snare":
        modes = int(rng.integers(2, 7))
        return {"f": logu(140, 380), "modes": modes, "amps": list(u(0.2, 1.0, 6)), "glide": u(0, 0.25), "tg": u(0.005, 0.03),
                "tt": u(0.03, 0.25), "wire_delay_s": u(0, 0.003), "lo": logu(150, 2500), "hi": logu(4000, 16000),
                "tn": u(0.05, 0.45), "mix": logu(0.3, 4), "stick": u(0, 0.8),
                "ring": u(0.1, 0.6) if rng.random() < 0.3 else 0.0, "ring_f": logu(400, 1000), "ring_tau": u(0.05, 0.2)}
    if role == "toms":
        return {"f": logu(60, 200), "step": u(2, 7), "modes": int(rng.integers(2, 6)), "amps": list(u(0.2, 1.0, 6)),
                "glide": u(0, 0.6), "tg": u(0.01, 0.08), "tt": u(0.15, 0.8), "stick": u(0.05, 0.5)}
    if role in WIDE_METALS:
        return wide_metal_params(role, rng)
    return synth_params(role, rng)


def wide_metal_params(role, rng):
    """synth_piece's metals over wider ranges (--wide-metals): darker and brighter, shorter and
    longer, fewer and more partials than synth_params draws."""
    u = rng.uniform
    logu = lambda lo, hi: log_uniform(rng, lo, hi)  # noqa: E731
    partials = lambda lo, hi, n: [logu(lo, hi) for _ in range(n)]  # noqa: E731
    if role == "hihat":
        return {"tc": logu(0.01, 0.12), "to": logu(0.2, 1.5), "lo": logu(2000, 10000),
                "partials": partials(200, 1500, int(rng.integers(4, 9))), "noise": logu(0.5, 8)}
    if role == "crash":
        return {"tp": u(0.5, 3.0), "tn": u(0.4, 3.0), "lo": logu(800, 6000), "pmix": logu(0.1, 3),
                "partials": partials(300, 12000, int(rng.integers(8, 21)))}
    return {"tp": u(0.8, 4.0), "tn": u(0.05, 0.8), "lo": logu(1500, 8000), "pmix": logu(0.5, 4),
            "partials": partials(300, 9000, int(rng.integers(6, 15)))}


def synth_params(role, rng):
    u = rng.uniform
    if role == "kick":
        return {"f0": u(90, 260), "f1": u(38, 70), "tf": u(0.01, 0.06), "ta": u(0.08, 0.5), "click": u(0, 0.6)}
    if role == "toms":
        return {"f": u(70, 140), "step": u(2, 6), "ta": u(0.15, 0.6)}
    if role == "snare":
        return {"f": u(150, 300), "tt": u(0.03, 0.15), "tn": u(0.06, 0.3), "lo": u(800, 3000), "hi": u(6000, 14000), "mix": u(0.5, 3)}
    if role == "hihat":
        return {"tc": u(0.015, 0.07), "to": u(0.25, 0.9), "lo": u(4000, 9000), "partials": list(u(300, 900, 6) * 1.0)}
    if role == "crash":
        return {"tp": u(0.6, 2.0), "tn": u(0.5, 1.8), "lo": u(2000, 6000), "pmix": u(0.2, 1.5), "partials": list(u(400, 9000, 12))}
    return {"tp": u(1.0, 3.0), "tn": u(0.05, 0.4), "lo": u(3000, 8000), "pmix": u(1.0, 3.0), "partials": list(u(500, 7000, 10))}


def synth_bank(role, rng, wide=False):
    p = wide_synth_params(role, rng) if wide else synth_params(role, rng)
    bank = {}
    for n in ROLES[role]:
        x = wide_synth_piece(role, n, rng, p) if wide else synth_piece(role, n, rng, p)
        layers = []
        for lo, hi, bright in ((0.0, 0.45, 0.35), (0.45, 0.8, 0.7), (0.8, 1.0, 1.0)):
            # Softer hits are darker: a gentler lowpass the harder the hit.
            sos = sig.butter(1, min(0.95, 0.08 + bright * 0.8), output="sos")
            y = sig.sosfilt(sos, x).astype(np.float32)
            layers.append((lo, hi, np.stack([y, y], 1) * 0.5))
        bank[n] = layers
    return bank


# --- random kits ----------------------------------------------------------------------------

def transform(x, rng, semitones, eq, decay_s, gain):
    """Re-pitch (by resampling), equalise, shorten and re-level one stereo one-shot."""
    r = 2 ** (semitones / 12)
    if abs(r - 1) > 1e-3:
        idx = np.arange(0, len(x) - 1, r)
        x = np.stack([np.interp(idx, np.arange(len(x)), x[:, c]) for c in range(2)], 1)
    for f, g_db, q in eq:
        b, a = peaking(f, g_db, q)
        x = sig.lfilter(b, a, x, axis=0)
    if decay_s:
        x = x * np.exp(-np.arange(len(x)) / SR / decay_s)[:, None]
    return trim(x * gain)


def peaking(f, g_db, q):
    """RBJ peaking-EQ biquad."""
    A = 10 ** (g_db / 40)
    w = 2 * np.pi * f / SR
    al = np.sin(w) / (2 * q)
    b = np.array([1 + al * A, -2 * np.cos(w), 1 - al * A])
    a = np.array([1 + al / A, -2 * np.cos(w), 1 - al / A])
    return b / a[0], a / a[0]


def combine_banks(bank, other, combine):
    """Each layer x of a bank's notes as combine(x, y), y the layer of other's same note nearest
    its velocity; notes other lacks stay as they are."""
    def nearest(layers, lo, hi):
        return min(layers, key=lambda l: abs((l[0] + l[1]) / 2 - (lo + hi) / 2))[2]
    return {note: layers if note not in other else [(lo, hi, combine(x, nearest(other[note], lo, hi))) for lo, hi, x in layers]
            for note, layers in bank.items()}


def sum_padded(x, y):
    z = np.zeros((max(len(x), len(y)), 2), dtype=np.float32)
    z[: len(x)] += x
    z[: len(y)] += y
    return z


def layered(bank, synth, ratio):
    """Each of a dev piece's layers with a synthesised one of its velocity under it, `ratio` as loud."""
    return combine_banks(bank, synth, lambda x, y: sum_padded(x, y * (ratio * np.abs(x).max() / (np.abs(y).max() + 1e-9))))


def onset_index(x, rel=0.1):
    a = np.abs(x).max(1)
    idx = np.nonzero(a > rel * (a.max() + 1e-12))[0]
    return int(idx[0]) if len(idx) else 0


def hybrid(body_bank, wire_bank, crossover_hz, wire_db):
    """A snare of two dev kits: one's body (below crossover_hz) under the other's wires (above),
    their onsets aligned, the wires wire_db against the body's peak."""
    low = sig.butter(4, crossover_hz, "lowpass", fs=SR, output="sos")
    high = sig.butter(4, crossover_hz, "highpass", fs=SR, output="sos")

    def cross(x, y):
        body, wires = sig.sosfilt(low, x, axis=0), sig.sosfilt(high, y, axis=0)
        shift = onset_index(x) - onset_index(y)
        wires = np.pad(wires, ((max(0, shift), 0), (0, 0)))[max(0, -shift):]
        return trim(sum_padded(body, wires * (10 ** (wire_db / 20) * np.abs(body).max() / (np.abs(wires).max() + 1e-9))))
    return combine_banks(body_bank, wire_bank, cross)


# --wide: the pieces whose variety unseen kits showed the dev kits lack, and how they are drawn
WIDE_ROLES = ("snare", "toms")
# --wide-metals: the hi-hats and cymbals drawn the same way, from wide_metal_params
WIDE_METALS = ("hihat", "crash", "ride")


def make_kit(rng, src_banks, allowed, wide=False, hybrids=False, metals=False):
    """A new kit {note: [(lo, hi, audio)]} and its recipe. With hybrids, most dev snares are
    two dev kits' snares crossed (hybrid); with metals, the hi-hats and cymbals are drawn as
    wide snares and toms are."""
    kit, recipe = {}, {}
    wide_roles = WIDE_ROLES + (WIDE_METALS if metals else ())
    for role, notes in ROLES.items():
        layer_db = None
        cross = None
        draw = rng.random()
        if wide and role in wide_roles:
            if draw < 0.4:
                bank, src = synth_bank(role, rng, wide=True), "synth"
            else:
                src = str(rng.choice(allowed))
                bank = src_banks[src]
                if hybrids and role == "snare" and rng.random() < 0.7:
                    other = str(rng.choice([k for k in allowed if k != src]))
                    cross = {"source2": other, "crossover_hz": round(float(np.exp(rng.uniform(np.log(500), np.log(3000)))), 1),
                             "wires_db": round(float(rng.uniform(-9, 6)), 1)}
                    bank = hybrid(bank, src_banks[other], cross["crossover_hz"], cross["wires_db"])
                if draw < 0.7:
                    layer_db = rng.uniform(-12, 0)
                    bank = layered(bank, synth_bank(role, rng, wide=True), 10 ** (layer_db / 20))
        elif draw < 0.2:
            bank, src = synth_bank(role, rng), "synth"
        else:
            src = str(rng.choice(allowed))
            bank = src_banks[src]
        semis_max = 6 if wide else 4
        semis = rng.uniform(-semis_max, semis_max) if rng.random() < 0.8 else 0.0
        eq = [(float(np.exp(rng.uniform(np.log(60), np.log(12000)))), rng.uniform(-10, 10), rng.uniform(0.5, 2.0))
              for _ in range(rng.integers(0, 4))]
        decay = rng.uniform(0.08, 0.6) * (4 if role in ("crash", "ride") else 1) if rng.random() < 0.3 else None
        gain = 10 ** (rng.uniform(-6, 6) / 20)
        side = rng.uniform(-0.4, 0.4)
        pan = np.array([1 - max(0.0, side), 1 + min(0.0, side)], dtype=np.float32)
        for n in notes:
            m = n
            while m not in bank and m in rc.FALLBACK:
                m = rc.FALLBACK[m]
            if m not in bank:
                continue
            kit[n] = [(lo, hi, transform(x * pan, rng, semis, eq, decay, gain)) for lo, hi, x in bank[m]]
        recipe[role] = {"source": src, "semitones": round(float(semis), 2), "eq": len(eq),
                        "decay_s": decay and round(float(decay), 3), "gain_db": round(float(20 * np.log10(gain)), 1),
                        **({"synth_layer_db": round(float(layer_db), 1)} if layer_db is not None else {}), **(cross or {})}
    room = rng.random() < 0.5
    recipe["room"] = {"tau_s": round(float(rng.uniform(0.08, 0.6)), 3), "wet_db": round(float(rng.uniform(-22, -8)), 1)} if room else None
    recipe["drive"] = round(float(rng.uniform(1.5, 6)), 2) if rng.random() < 0.3 else None
    return kit, recipe


def render(kit, recipe, notes, length, rng):
    n = int(length * SR) + SR * 3
    out = np.zeros((n, 2), dtype=np.float32)
    ohat = np.zeros((n, 2), dtype=np.float32)
    for t, note, vel in notes:
        layers = kit.get(note)
        if not layers:
            continue
        vv = vel / 127.0
        cand = [l for l in layers if l[0] <= vv <= l[1]] or [min(layers, key=lambda l: abs((l[0] + l[1]) / 2 - vv))]
        x = cand[int(rng.integers(len(cand)))][2]
        s = int(round(t * SR))
        if s >= n:
            continue
        if note in (42, 44):  # a closed or pedal hit chokes the open hi-hat
            e = min(n, s + 441)
            ohat[s:e] *= np.linspace(1, 0, e - s, dtype=np.float32)[:, None]
            ohat[e:] = 0
        e = min(n, s + len(x))
        (ohat if note == 46 else out)[s:e] += x[: e - s] * (vv ** 1.3)
    y = out + ohat
    if recipe["room"]:
        tau = recipe["room"]["tau_s"]
        ir_t = np.arange(int(tau * 5 * SR)) / SR
        ir = rng.standard_normal((len(ir_t), 2)).astype(np.float32) * np.exp(-ir_t / tau)[:, None]
        ir /= np.sqrt((ir ** 2).sum(0, keepdims=True))
        wet = np.stack([sig.fftconvolve(y[:, c], ir[:, c])[:n] for c in range(2)], 1)
        y = y + wet * 10 ** (recipe["room"]["wet_db"] / 20)
    if recipe["drive"]:
        d = recipe["drive"]
        pk = np.abs(y).max() + 1e-9
        y = np.tanh(d * y / pk) / np.tanh(d) * pk
    return y.astype(np.float32)


def noise_bursts(n, level, rng):
    """Steady white or pink noise bursts, which are no drum: the network must stay quiet in them."""
    out = np.zeros((n, 2), dtype=np.float32)
    for _ in range(rng.integers(2, 9)):
        d = int(rng.uniform(0.1, 2.0) * SR)
        s = int(rng.integers(0, max(1, n - d)))
        x = rng.standard_normal((d, 2)).astype(np.float32)
        if rng.random() < 0.5:  # pink: Kellet's economy filter
            x = sig.lfilter([0.049922035, -0.095993537, 0.050612699, -0.004408786],
                            [1, -2.494956002, 2.017265875, -0.522189400], x, axis=0).astype(np.float32) * 8
        a = max(1, int(rng.uniform(0.001, 0.03) * SR))
        r = max(1, int(rng.uniform(0.005, 0.1) * SR))
        env = np.ones(d, dtype=np.float32)
        env[:a] = np.linspace(0, 1, a)
        env[-r:] = np.minimum(env[-r:], np.linspace(1, 0, r))
        out[s:s + d] += x * env[:, None] * level * 10 ** (rng.uniform(-24, 0) / 20)
    return out


RIDE_SHARE = 0.5  # --rides: the share of grooves kept on a ride


def fill_pattern(rng):
    """[(time_s, note, velocity)], about 25 s of what songs have little of: tom grooves, long
    fills over every tom, crash and ride accents, cymbal chokes against kicks."""
    bpm = rng.uniform(70, 180)
    six = 60.0 / bpm / 4
    bars = int(np.clip(25.0 / (16 * six), 4, 20))
    toms = [n for n in ROLES["toms"] if rng.random() < 0.8] or [45]
    toms.sort(reverse=True)  # high to low
    notes = []
    for bar in range(bars):
        mode = rng.choice(["tomgroove", "fill", "ride", "crashes"], p=[0.3, 0.3, 0.2, 0.2])
        for s in range(16):
            pos = bar * 16 + s
            if s in (0, 8) or rng.random() < 0.15:
                notes.append((pos, 36, rng.integers(60, 128)))
            if mode == "tomgroove":
                if s % 2 == 0 or rng.random() < 0.4:
                    notes.append((pos, int(rng.choice(toms)), rng.integers(50, 128)))
                if s in (4, 12) and rng.random() < 0.5:
                    notes.append((pos, 38, rng.integers(70, 128)))
            elif mode == "fill":
                k = min(len(toms) - 1, s * len(toms) // 16 + int(rng.integers(-1, 2)))
                if rng.random() < 0.85:
                    notes.append((pos, toms[max(0, k)], rng.integers(50, 128)))
                if rng.random() < 0.15:
                    notes.append((pos, 38, rng.integers(50, 128)))
            elif mode == "ride":
                if s % 2 == 0:
                    notes.append((pos, int(rng.choice([51, 51, 51, 53, 59])), rng.integers(50, 120)))
                if s in (4, 12):
                    notes.append((pos, 38, rng.integers(70, 128)))
                if s % 4 == 2 and rng.random() < 0.5:
                    notes.append((pos, 44, rng.integers(40, 100)))
            else:
                if s % 4 == 0:
                    notes.append((pos, int(rng.choice([49, 57, 55, 52], p=[0.55, 0.25, 0.1, 0.1])), rng.integers(80, 128)))
                if s in (4, 12):
                    notes.append((pos, 38, rng.integers(70, 128)))
                if rng.random() < 0.2:
                    notes.append((pos, int(rng.choice(toms)), rng.integers(60, 128)))
        if rng.random() < 0.6:
            notes.append((bar * 16 + 16, int(rng.choice([49, 57])), rng.integers(90, 128)))
    out = []
    for pos, note, vel in notes:
        t = pos * six + rng.normal(0, 0.004)
        out.append((max(0.0, float(t) + 0.2), int(note), int(vel)))
    out.sort()
    return out


# GM percussion no drum kit role plays (the whistles, 71 and 72, are tones, left out).
HAND_NOTES = [39, 54, 56, 58] + list(range(60, 71)) + list(range(73, 82))
HAND_PART_SHARE = 0.6  # pattern and fill clips that get a hand percussion part


def hand_banks(dev_kits, cache):
    """{soundfont: bank of HAND_NOTES} of the dev soundfonts (the Hydrogen kits have none)."""
    path = os.path.join(cache, "hand_banks.pkl")
    if os.path.exists(path):
        return pickle.load(open(path, "rb"))
    out = {k: sf2_bank(rc.SF2[k], HAND_NOTES) for k in dev_kits if k in rc.SF2}
    pickle.dump(out, open(path, "wb"))
    return out


def hand_kit(rng, banks):
    """{note: layers} of one dev soundfont's hand percussion, each instrument re-pitched, equalised,
    re-levelled and panned on its own; and its recipe."""
    src = str(rng.choice(sorted(banks)))
    kit = {}
    for note, layers in banks[src].items():
        semis = rng.uniform(-4, 4)
        eq = [(float(np.exp(rng.uniform(np.log(100), np.log(12000)))), rng.uniform(-10, 10), rng.uniform(0.5, 2.0))
              for _ in range(rng.integers(0, 3))]
        gain = 10 ** (rng.uniform(-8, 8) / 20)
        side = rng.uniform(-0.6, 0.6)
        pan = np.array([1 - max(0.0, side), 1 + min(0.0, side)], dtype=np.float32)
        kit[note] = [(lo, hi, transform(x * pan, rng, semis, eq, None, gain)) for lo, hi, x in layers]
    return kit, {"source": src}


def hand_part(rng, notes, kit):
    """[(time_s, note, velocity)]: one to three hand percussion instruments playing on a share of the
    drums' hits and of the midpoints between them, as a tambourine doubles a backbeat or a shaker
    fills the eighths."""
    times = np.unique(np.round([t for t, _, _ in notes], 3))
    if len(times) < 2:
        return []
    slots = np.sort(np.concatenate([times, (times[:-1] + times[1:]) / 2]))
    out = []
    for note in rng.choice(sorted(kit), size=int(rng.integers(1, 4)), replace=False):
        share = rng.uniform(0.15, 0.7)
        lo, hi = sorted(rng.integers(30, 128, 2))
        for t in slots[rng.random(len(slots)) < share]:
            out.append((max(0.0, float(t + rng.normal(0, 0.003))), int(note), int(rng.integers(lo, hi + 1))))
    return out


def song_excerpt(song, rng, seconds=30.0):
    """(notes, accompaniment) of a random stretch of a dev song, times from 0.2 s."""
    m = mido.MidiFile(os.path.join(rc.SONGS, song + ".mid"))
    notes = rc.drum_notes(m)
    if not notes:
        return None
    start = rng.uniform(0, max(0.0, notes[-1][0] - seconds))
    sel = [(t - start + 0.2, n, v) for t, n, v in notes if start <= t < start + seconds]
    return sel, start - 0.2


def main():
    out = sys.argv[1]
    arg = lambda k, d: sys.argv[sys.argv.index(k) + 1] if k in sys.argv else d  # noqa: E731
    count = int(arg("--kits", "100"))
    first = int(arg("--first", "0"))
    seed = int(arg("--seed", "11"))
    exclude = arg("--exclude", None)
    with_fills = "--fills" in sys.argv
    with_noise = "--no-noise" not in sys.argv
    wide = "--wide" in sys.argv
    hybrids = "--hybrids" in sys.argv
    metals = "--wide-metals" in sys.argv
    rides = "--rides" in sys.argv
    hand = "--hand-percussion" in sys.argv
    if hybrids and not wide:
        sys.exit("render_kits.py: --hybrids crosses the snares --wide draws from dev kits: give --wide too")
    if metals and not wide:
        sys.exit("render_kits.py: --wide-metals widens what --wide draws: give --wide too")
    split = json.load(open(os.path.join(HERE, "dev-split.json")))
    allowed = [k for k in split["kits"] if k != exclude]
    os.makedirs(out, exist_ok=True)
    src_banks = banks(split["kits"], out)
    if "--normalise-levels" in sys.argv:
        src_banks = normalise_levels(src_banks)
    accs = rp.accompaniments(split["songs"], out)
    hand_src = hand_banks(split["kits"], out) if hand else None
    manifest_path = os.path.join(out, "kits.json")
    manifest = json.load(open(manifest_path)) if os.path.exists(manifest_path) else {}
    for i in range(first, first + count):
        name = f"aug_{i:04d}"
        d = os.path.join(out, name)
        done = os.path.exists(os.path.join(d, "song.tsv"))
        if done and name in manifest:
            continue
        rng = np.random.default_rng(seed * 1000003 + i)
        kit, recipe = make_kit(rng, src_banks, allowed, wide, hybrids, metals)
        recipe["excludes"] = exclude
        if hand:  # its own generator: the drum kit is the one the set would have without the flag
            hrng = np.random.default_rng(seed * 1000003 + i + 500000)
            hkit, recipe["hand_percussion"] = hand_kit(hrng, hand_src)
            kit = {**kit, **hkit}
        if done:  # rendered by a run whose kits.json another run overwrote: the recipe again
            manifest[name] = recipe
            continue
        os.makedirs(d, exist_ok=True)
        si = int(rng.integers(len(split["songs"])))
        ex = song_excerpt(split["songs"][si], rng)
        clips = [("pat", rp.pattern(rng, RIDE_SHARE if rides else None), None)]
        if ex:
            clips.append(("song", ex[0], (si, ex[1])))
        if with_fills:
            clips.append(("fill", fill_pattern(rng), None))
        for clip, notes, acc_at in clips:
            if not notes:
                continue
            if hand and clip != "song" and hrng.random() < HAND_PART_SHARE:
                notes = sorted(notes + hand_part(hrng, notes, hkit))
            length = notes[-1][0] + 1.0
            drums = render(kit, recipe, notes, length, rng)[: int((length + 1.0) * SR)]
            if clip == "pat" and with_noise and rng.random() < 0.35:
                drums += noise_bursts(len(drums), np.sqrt(np.mean(drums ** 2) + 1e-12), rng)
            if acc_at is None:
                acc = accs[int(rng.integers(len(accs)))]
                a0 = int(rng.integers(0, max(1, len(acc) - len(drums))))
            else:
                acc = accs[acc_at[0]]
                a0 = max(0, int(acc_at[1] * SR))
            rp.write_clip(d, clip, drums, acc, a0, notes, rng, (-6, 8))
        manifest[name] = recipe
        print(name, json.dumps({k: v["source"] for k, v in recipe.items() if isinstance(v, dict) and "source" in v}), flush=True)
        if i % 10 == 0:
            json.dump(manifest, open(manifest_path, "w"), indent=0)
    json.dump(manifest, open(manifest_path, "w"), indent=0)


if __name__ == "__main__":
    main()
