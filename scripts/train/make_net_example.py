#!/usr/bin/python3
"""Store a small example for the C++ test that OnsetNetwork computes what torch computes.

usage: make_net_example.py MODEL.txt.pt[,MODEL2.txt.pt...] FEATURES.f32 OUT.txt   (several: an ensemble)
Writes: frames count, then per frame the input features (48 or 72), then per frame the
10 torch activations of the same frames (model output t about frame t - lookahead,
unshifted, as OnsetNetwork::step() returns them after reset()).
"""
import sys

import numpy as np
import torch

import dataset
import model


def main():
    nets = model.load_ensemble(sys.argv[1])
    x = np.fromfile(sys.argv[2], dtype=np.float32).reshape(-1, nets[0].bands)
    # A stretch with hits in it, from the start of the file (silence before, as after reset()).
    x = x[:160]
    ps = []
    for net in nets:
        pad = np.full((net.reach, net.bands), -120.0, dtype=np.float32)
        with torch.no_grad():
            ps.append(torch.sigmoid(net(torch.from_numpy(np.concatenate([pad, x]))[None]))[0].numpy())
    p = np.mean(ps, axis=0)
    with open(sys.argv[3], "w") as f:
        f.write(f"{len(x)}\n")
        for row in x:
            f.write(" ".join(f"{v:.9g}" for v in row) + "\n")
        for row in p:
            f.write(" ".join(f"{v:.9g}" for v in row) + "\n")


if __name__ == "__main__":
    main()
