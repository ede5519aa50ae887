#!/usr/bin/python3
"""Whether the notes' velocities follow how hard the drums were hit.

usage: bench/velocity_score.py PAIRS [PAIRS...]   (REF<TAB>EST per line, as --score-pairs reads)
Each estimated note is matched to the nearest reference hit of its group (KD, SD, HH, TT, CY)
within 30 ms. Per file and group, the rank correlation (Spearman) of the reference velocities
and the notes' velocities over the matched hits; printed per group: the median over the files
where 10 hits or more matched and the reference velocities vary, and how many such files.
Ranks within a file, since each kit and mix has a loudness of its own. The groups are the
corpus's classes (corpus.CLASS), open and closed hi-hats as one, rides among the cymbals.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from corpus import CLASS  # noqa: E402

GROUPS = ("KD", "SD", "HH", "TT", "CY")
GROUP_OF = {note: GROUPS.index({"HHC": "HH", "HHO": "HH", "RD": "CY"}.get(c, c)) for note, c in CLASS.items()}
MATCH_S, MIN_HITS = 0.03, 10


def notes(path):
    out = [[] for _ in GROUPS]
    for line in open(path):
        f = line.rstrip("\n").split("\t")
        if len(f) >= 3 and f[1].lstrip("-").isdigit() and int(f[1]) in GROUP_OF:
            out[GROUP_OF[int(f[1])]].append((float(f[0]), float(f[2])))
    return out


def ranks(x):
    """Ranks from 0, ties given the mean of their ranks."""
    order = np.argsort(x, kind="stable")
    r = np.empty(len(x))
    r[order] = np.arange(len(x))
    for v in np.unique(x):
        tie = x == v
        r[tie] = r[tie].mean()
    return r


def spearman(a, b):
    ra, rb = ranks(np.asarray(a, float)), ranks(np.asarray(b, float))
    if ra.std() == 0 or rb.std() == 0:
        return 0.0  # every note at one velocity follows nothing
    return float(np.corrcoef(ra, rb)[0, 1])


def file_correlations(ref_path, est_path):
    ref, est = notes(ref_path), notes(est_path)
    out = [None] * len(GROUPS)
    for g in range(len(GROUPS)):
        if not ref[g] or not est[g]:
            continue
        rt = np.array([t for t, _ in ref[g]])
        pairs = []
        for t, v in est[g]:
            i = int(np.argmin(np.abs(rt - t)))
            if abs(rt[i] - t) <= MATCH_S:
                pairs.append((ref[g][i][1], v))
        if len(pairs) >= MIN_HITS and np.std([p[0] for p in pairs]) > 0:
            out[g] = spearman([p[0] for p in pairs], [p[1] for p in pairs])
    return out


def median_correlations(pairs_files):
    """Per group: the median correlation over the files that count, and how many count."""
    per_group = [[] for _ in GROUPS]
    for pairs in pairs_files:
        for line in open(pairs):
            if line.strip():
                ref_path, est_path = line.rstrip("\n").split("\t")[:2]
                for g, r in enumerate(file_correlations(ref_path, est_path)):
                    if r is not None:
                        per_group[g].append(r)
    return {name: {"median": float(np.median(c)) if c else None, "files": len(c)} for name, c in zip(GROUPS, per_group)}


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("velocity rank correlation, median over files (files): " +
          "  ".join(f"{name} {v['median']:.2f} ({v['files']})" if v["files"] else f"{name} - (0)" for name, v in median_correlations(sys.argv[1:]).items()))


if __name__ == "__main__":
    main()
