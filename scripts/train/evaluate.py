"""Peak picking as in PercussionDetector (C++), and scoring as in the reference bench.

pick() mirrors PercussionDetector::Impl::network_frame(): per scored group the union
activation 1 - prod(1 - p) must reach the group's threshold and, with the peak picker, be a
local peak (>= previous frame, > next frame), with the rise picker reach the threshold from
below or rise above it again after falling; the group's most active class is named; hits of one
class closer than the minimum interval are dropped.
"""
import numpy as np
import mir_eval

import dataset

GROUP_NAMES = ["KD", "SD", "HH", "TT", "CY"]


def union(p):
    """p [T, classes] -> [T, groups]."""
    return np.stack([1 - np.prod(1 - p[:, g], axis=1) for g in dataset.GROUPS], axis=1)


# OnsetNetwork::Picker of the model being scored: "peak" or "rise" (set by train.py, ship.py).
PICKER = "peak"

# PercussionDetector's rise gate: an onset at frame j against the loudest of j-8 .. j-3.
RISE_FROM_HOPS, RISE_TO_HOPS = 8, 3
NO_MIN_RISE_DB = -100.0


def bands_level_db(x, first, last):
    """x [T, bands] in dB -> [T] energy of bands first..last in dB."""
    return 10 * np.log10(np.sum(10 ** (x[:, first:last + 1] / 10), axis=1) + 1e-12)


# An onset's level is the loudest of its frame and ONSET_SPAN_HOPS after it (kOnsetSpanHops),
# one more with the rise picker, which names a hit up to a hop before the peak picker would.
ONSET_SPAN_HOPS = 2


def rise_db(level, j):
    before = level[max(0, j - RISE_FROM_HOPS):max(0, j - RISE_TO_HOPS) + 1].max()
    span = ONSET_SPAN_HOPS + (1 if PICKER == "rise" else 0)
    return level[j:j + span + 1].max() - before


def pick(p, thresholds, offset_hops, min_interval_s=0.030, only_group=None, x=None, min_rise=None, vbands=None):
    """p [T, classes] activations aligned to frames -> [(time_s, class, group)]. With x (the
    band energies), min_rise (dB per class) and vbands ((first, last) band per class), a hit
    whose bands rise less than its class's min_rise over the frames before it is dropped."""
    u = union(p)
    levels = {}
    out = []
    last = np.full(len(dataset.CLASSES), -1e9)
    hop_s = dataset.hop() / dataset.RATE
    for g, members in enumerate(dataset.GROUPS):
        if only_group is not None and g != only_group:
            continue
        a = u[:, g]
        thr = thresholds[g]
        prev = np.concatenate([[1.0], a[:-1]])
        if PICKER == "rise":
            before = np.concatenate([[1.0, 1.0], a[:-2]])[:len(a)]
            fires = np.nonzero((a >= thr) & ((prev < thr) | ((a > prev) & (prev < before))))[0]
            fires = fires[fires >= 2]
        else:
            nxt = np.concatenate([a[1:], [0.0]])
            fires = np.nonzero((a >= thr) & (a >= prev) & (a > nxt))[0]
        for j in fires:
            c = members[int(np.argmax(p[j, members]))]
            if min_rise is not None and min_rise[c] > NO_MIN_RISE_DB:
                if c not in levels:
                    levels[c] = bands_level_db(x, *vbands[c])
                if rise_db(levels[c], j) < min_rise[c]:
                    continue
            t = (j + offset_hops) * hop_s
            out.append((t, c, g))
    out.sort()
    kept = []
    for t, c, g in out:
        if t - last[c] >= min_interval_s:
            last[c] = t
            kept.append((t, c, g))
    return kept


def ref_times(hits, g, merge=0.015):
    t = sorted(h[0] for h in hits if dataset.CLASSES[h[1]] and h[1] in dataset.GROUPS[g])
    out = []
    for x in t:
        if not out or x - out[-1] > merge:
            out.append(x)
    return np.array(out)


def counts(ref_hits, est, window=0.05):
    """Per group [matched, n_ref, n_est], and the timing offsets (est - ref)."""
    res = np.zeros((len(dataset.GROUPS), 3))
    offs = []
    for g in range(len(dataset.GROUPS)):
        r = ref_times(ref_hits, g)
        e = ref_times([(t, c) for t, c, gg in est if gg == g], g)
        m = mir_eval.util.match_events(r, e, window) if len(r) and len(e) else []
        res[g] = (len(m), len(r), len(e))
        offs += [e[j] - r[i] for i, j in m]
    return res, offs


def fscores(c):
    p = np.where(c[:, 2] > 0, c[:, 0] / np.maximum(c[:, 2], 1), 0)
    r = np.where(c[:, 1] > 0, c[:, 0] / np.maximum(c[:, 1], 1), 0)
    return np.where(p + r > 0, 2 * p * r / np.maximum(p + r, 1e-9), 0)
