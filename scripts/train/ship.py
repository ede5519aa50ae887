#!/usr/bin/python3
"""Export a trained network with thresholds and timing chosen on held-out kits.

usage: ship.py FINAL.pt OUT.txt FOLD_REPORT.json...
The final network is trained on every dev kit, so it has no held-out data of its own;
its thresholds and onset offset are the means of those the leave-one-kit-out folds chose.
"""
import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export_model  # noqa: E402
import model  # noqa: E402


def main():
    net = model.load(sys.argv[1])
    reports = [json.load(open(p)) for p in sys.argv[3:]]
    mean = lambda key: [float(v) for v in np.mean([r[key] for r in reports], axis=0)]
    offset = float(np.mean([r["onset_offset_hops"] for r in reports]))
    export_model.export(net, sys.argv[2], mean("thresholds_drums"), mean("thresholds_mix"), offset)
    print("thresholds drums", mean("thresholds_drums"), "mix", mean("thresholds_mix"), "offset", offset)


if __name__ == "__main__":
    main()
