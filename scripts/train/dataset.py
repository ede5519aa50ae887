"""Features and labels for training, made by the plugin's own front end.

Features come from build/bin/vdrum-dsp-features (the C++ BandFrontend), never from a
Python re-implementation, so training and the plugin see the same numbers.
"""
import os
import subprocess

import numpy as np

BANDS = 48         # BandFrontend::kBandCount: the mel bands of the short window, 30 Hz .. 16 kHz
LONG_WINDOW_BANDS = 24  # BandFrontend::kLongWindowBandCount, 30 Hz .. 1 kHz, feature version 2 only
RATE = 44100
# BandFrontend's feature versions: 1 the short window's bands, 2 those and the long window's
# (offline models), 3 version 1's bands at a shorter hop (for a live model: one more frame of
# look-ahead within 512 frames). Set before any features() call, as train.py does.
FEATURE_VERSION = 1
# Frames at 44.1 kHz per feature frame: BandFrontend::kHopAt44k, kShortHopAt44k for version 3.
HOPS = {1: 128, 2: 128, 3: 120}


def hop(version=None):
    return HOPS[version or FEATURE_VERSION]


def feature_count(version=None):
    return BANDS + (LONG_WINDOW_BANDS if (version or FEATURE_VERSION) == 2 else 0)
CLASSES = ["kick", "snare", "hihat_closed", "hihat_open", "hihat_pedal",
           "tom_high", "tom_mid", "tom_floor", "crash", "ride"]
# General MIDI note -> class index (parameters.hpp order). Other percussion is a negative.
NOTE_CLASS = {35: 0, 36: 0, 37: 1, 38: 1, 40: 1, 42: 2, 46: 3, 44: 4,
              48: 5, 50: 5, 45: 6, 47: 6, 41: 7, 43: 7,
              49: 8, 52: 8, 55: 8, 57: 8, 51: 9, 53: 9, 59: 9}
# Scored groups (score.py: KD SD HH TT CY).
GROUPS = [[0], [1], [2, 3, 4], [5, 6, 7], [8, 9]]


def features(tool, audio_path, cache_dir):
    """float32 [frames, feature_count()] from the C++ front end, cached next to the corpus."""
    os.makedirs(cache_dir, exist_ok=True)
    # Keyed by the front end's feature version (BandFrontend::kFeatureVersion): bump both
    # together when the features change.
    key = audio_path.replace("/", "_").strip("_") + f".v{FEATURE_VERSION}.f32"
    out = os.path.join(cache_dir, key)
    if not os.path.exists(out):
        version = [] if FEATURE_VERSION == 1 else ["--feature-version", str(FEATURE_VERSION)]
        # Written aside and renamed: a run beside this one must never map a half-written file.
        part = f"{out}.{os.getpid()}.part"
        subprocess.run([tool, *version, audio_path, part], check=True, stdout=subprocess.DEVNULL)
        os.replace(part, out)
    if os.path.getsize(out) == 0:  # shorter than a hop (numpy cannot map an empty file)
        return np.zeros((0, feature_count()), dtype=np.float32)
    # Mapped, not read: runs trained side by side share the cached features' pages.
    return np.memmap(out, dtype=np.float32, mode="r").reshape(-1, feature_count())


def use_feature_version_of(nets):
    """Features for these networks from now on (they must agree: model.load_ensemble)."""
    global FEATURE_VERSION
    versions = {n.feature_version for n in nets}
    if len(versions) != 1:
        raise ValueError(f"networks trained on different features: {sorted(versions)}")
    FEATURE_VERSION = versions.pop()


def onsets(tsv_path, playable=None):
    """[(time_s, class_index, velocity)] of the hits the detector should name; with
    `playable` (a set of notes) only the hits the kit really sounded."""
    rows = []
    for line in open(tsv_path):
        p = line.split("\t")
        if len(p) < 3:
            continue
        note = int(float(p[1]))
        if note in NOTE_CLASS and (playable is None or note in playable):
            rows.append((float(p[0]), NOTE_CLASS[note], int(float(p[2]))))
    return rows


def labels(hits, frames):
    """[frames, classes] targets: 1 on the hop that holds the onset sample."""
    y = np.zeros((frames, len(CLASSES)), dtype=np.float32)
    for t, c, _ in hits:
        j = int(round(t * RATE)) // hop()
        if 0 <= j < frames:
            y[j, c] = 1.0
    return y
