#!/usr/bin/python3
"""Raise a shipped model's rise gates until steady noise is quiet, without its networks.

usage: quiet_gates.py MODEL.txt --transcribe build/bin/vdrum-transcribe [-o OUT.txt]
ship.py chooses each group's gate among the quiet ones by its F on the folds; a model whose
fold networks are gone cannot be weighed so. Here each group's gate becomes the smallest value
of ship.py's grid, never below its present one, with which vdrum-transcribe (the detector's own
code, on the model file as it ships) names no hit inside ship.py's steady noise with either
preset. No drum recording is read: the rule spends nothing of the held-out material.
--kick-lowpass-ms MS writes a kick_rise_lowpass_ms line (the kick's gate on the input's low-passed
peak over the MS before the onset) and chooses the kick's gate afresh, the smallest quiet one.
"""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import evaluate  # noqa: E402
import export_model  # noqa: E402
import ship  # noqa: E402

PRESETS = ("drum_bus", "full_mix")


def hits_per_group(transcribe, model_path, noise_path, steady):
    """Hits inside the steady parts, per group, summed over both presets."""
    hits = [0] * len(dataset.GROUPS)
    group_of = {c: g for g, members in enumerate(dataset.GROUPS) for c in members}
    for preset in PRESETS:
        out = subprocess.run([transcribe, noise_path, "--model", model_path, "--preset", preset, "--tsv", "-o", "-", "-q"],
                             check=True, capture_output=True, text=True).stdout
        for row in out.splitlines():
            t, note = float(row.split("\t")[0]), int(row.split("\t")[1])
            if note in dataset.NOTE_CLASS and any(a <= t < b for a, b in steady):
                hits[group_of[dataset.NOTE_CLASS[note]]] += 1
    return hits


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("--transcribe", required=True)
    ap.add_argument("-o", "--out", help="default: rewrite MODEL")
    ap.add_argument("--noise-bursts", type=int, default=ship.NOISE_BURSTS, help="as ship.py's")
    ap.add_argument("--kick-lowpass-ms", type=float, default=None,
                    help="the kick's rise gate on the low-passed peak over this span (its gate chosen afresh)")
    a = ap.parse_args()
    lines = open(a.model).read().split("\n")
    present = export_model.read_line(lines, "min_rise_db")
    if a.kick_lowpass_ms:
        lines = export_model.with_kick_rise_lowpass(lines, a.kick_lowpass_ms)
        present[dataset.GROUPS[0][0]] = ship.RISE_GRID_DB[0]  # another measure: its gate from the grid's lowest
    with tempfile.TemporaryDirectory() as tmp:
        noise_path = os.path.join(tmp, "steady_noise.flac")
        steady = ship.write_steady_noise(noise_path, a.noise_bursts)
        hits = {}
        for gate in ship.RISE_GRID_DB:
            path = os.path.join(tmp, "trial.txt")
            open(path, "w").write("\n".join(export_model.with_line(lines, "min_rise_db", [max(p, gate) for p in present])))
            hits[gate] = hits_per_group(a.transcribe, path, noise_path, steady)
    gates = list(present)
    for g, members in enumerate(dataset.GROUPS):
        quiet = [v for v in ship.RISE_GRID_DB if hits[v][g] == 0] or [ship.RISE_GRID_DB[-1]]
        for c in members:
            gates[c] = max(present[c], quiet[0])
        # A gate under the present one is never tried (the file keeps its own): not printed.
        tried = [v for v in ship.RISE_GRID_DB if v >= min(present[c] for c in members)]
        print(evaluate.GROUP_NAMES[g], "hits in steady noise per gate tried (dB):", {v: hits[v][g] for v in tried},
              "->", [gates[c] for c in members])
        if hits[quiet[0]][g]:
            print(f"quiet_gates.py: warning: {evaluate.GROUP_NAMES[g]} still fires in steady noise")
    open(a.out or a.model, "w").write("\n".join(export_model.with_line(lines, "min_rise_db", gates)))
    print("wrote", a.out or a.model)


if __name__ == "__main__":
    main()
