#!/usr/bin/python3
"""Steady noise that is no drum, for the networks to learn as such (train.py --noise).

usage: render_noise.py OUT_DIR [--files 24] [--seconds 60] [--seed 31]
Each file is silence with noises in it: white, pink, brown, band-passed or high-passed, from
-50 to -14 dBFS RMS, 0.5 to 4 s long, some slowly swelling; each fades in over 80 to 400 ms
(no attack: an abrupt burst is an attack, which the networks may name) and ends cut off or
faded out. OUT_DIR/noise_NN.flac, with an empty OUT_DIR/noise_NN.tsv: not one hit.
"""
import argparse
import os

import numpy as np
import soundfile

RATE = 44100


def coloured(rng, n):
    """n samples of unit-RMS noise of a random colour."""
    spec = np.fft.rfft(rng.normal(0.0, 1.0, n))
    f = np.fft.rfftfreq(n, 1.0 / RATE)
    f[0] = f[1]
    kind = rng.choice(["white", "pink", "brown", "band", "high"])
    if kind == "pink":
        spec /= np.sqrt(f)
    elif kind == "brown":
        spec /= f
    elif kind == "band":
        centre, octaves = np.exp(rng.uniform(np.log(200.0), np.log(12000.0))), rng.uniform(0.5, 3.0)
        spec *= np.exp(-0.5 * (np.log2(f / centre) / (octaves / 2)) ** 2)
    elif kind == "high":
        spec *= 1.0 / (1.0 + (rng.uniform(1000.0, 8000.0) / f) ** 4)
    x = np.fft.irfft(spec, n)
    return x / (np.sqrt(np.mean(x ** 2)) + 1e-12), kind


def fade(n):
    return 0.5 - 0.5 * np.cos(np.pi * np.arange(n) / max(1, n))


def render(rng, seconds):
    out = np.zeros((int(RATE * seconds), 2))
    t = rng.uniform(0.2, 1.0)
    while True:
        length = rng.uniform(0.5, 4.0)
        i, n = int(RATE * t), int(RATE * length)
        if i + n >= len(out):
            break
        gain = 10 ** (rng.uniform(-50.0, -14.0) / 20)
        env = np.ones(n)
        if rng.random() < 0.3:  # a slow swell or sag of a few dB
            env *= 10 ** (rng.uniform(-4.0, 4.0) * np.sin(np.pi * np.arange(n) / n * rng.uniform(0.5, 2.0)) / 20)
        rise = int(RATE * rng.uniform(0.08, 0.4))
        env[:rise] *= fade(rise)
        if rng.random() < 0.5:
            fall = int(RATE * rng.uniform(0.05, 0.4))
            env[n - fall:] *= fade(fall)[::-1]
        left, _ = coloured(rng, n)
        right = left if rng.random() < 0.5 else coloured(rng, n)[0]
        out[i:i + n, 0] += gain * env * left
        out[i:i + n, 1] += gain * env * right
        t += length + rng.uniform(0.2, 1.5)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--files", type=int, default=24)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=31)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rng = np.random.default_rng(a.seed)
    for k in range(a.files):
        base = os.path.join(a.out, f"noise_{k:02d}")
        soundfile.write(base + ".flac", render(rng, a.seconds).astype(np.float32), RATE)
        open(base + ".tsv", "w").close()
    print(f"render_noise: {a.files} files of {a.seconds:.0f} s in {a.out}")


if __name__ == "__main__":
    main()
