"""The onset network: causal dilated convolutions over front-end frames.

Valid (unpadded) convolutions: an input of T + reach frames gives T outputs, output t
seeing inputs t .. t + reach, exactly what OnsetNetwork::step() computes in C++ once its
history holds the frames before. Output t is about input frame t + reach - lookahead.
"""
import torch
import torch.nn as nn

import dataset

# Frames of look-ahead: the live plugin's latency allows 2 (4 hops in all, 512 frames at 44.1 kHz);
# an offline model (vdrum-transcribe) may see further into the hit's decay.
LOOKAHEAD = 2
# Band energies below this (dBFS) are all alike: rises out of near-silence mean nothing.
FLOOR_DB = -80.0
# (out channels, kernel, dilation); the last layer is 1x1 to the classes.
ARCH = [(48, 5, 1), (48, 3, 2), (48, 3, 4), (48, 3, 8)]


class OnsetNet(nn.Module):
    def __init__(self, arch=ARCH, bands=None, classes=len(dataset.CLASSES), lookahead=LOOKAHEAD,
                 feature_version=1):
        super().__init__()
        self.arch = [tuple(a) for a in arch]
        self.lookahead = lookahead
        self.feature_version = feature_version  # BandFrontend's, as dataset.FEATURE_VERSION
        bands = bands or dataset.feature_count(feature_version)
        self.bands = bands
        self.register_buffer("mean", torch.zeros(bands))
        self.register_buffer("scale", torch.ones(bands))
        layers, width = [], bands
        self.spec = []
        for out, k, d in arch:
            layers.append(nn.Conv1d(width, out, k, dilation=d))
            self.spec.append((width, out, k, d, "relu"))
            width = out
        layers.append(nn.Conv1d(width, classes, 1))
        self.spec.append((width, classes, 1, 1, "sigmoid"))
        self.convs = nn.ModuleList(layers)
        self.reach = sum((k - 1) * d for _, _, k, d, _ in self.spec)
        if not 0 <= lookahead <= self.reach:
            raise ValueError(f"lookahead {lookahead} outside 0..{self.reach} (the network's reach)")

    def forward(self, x):
        """x: [B, T + reach, bands] in dB -> logits [B, T, classes]."""
        h = ((torch.clamp(x, min=FLOOR_DB) - self.mean) * self.scale).transpose(1, 2)
        for i, c in enumerate(self.convs):
            h = c(h)
            if i + 1 < len(self.convs):
                h = torch.relu(h)
        return h.transpose(1, 2)


def parse_arch(text):
    """"64x5x1,64x3x2" -> [(64, 5, 1), (64, 3, 2)] (channels x kernel x dilation)."""
    return [tuple(int(v) for v in layer.split("x")) for layer in text.split(",")]


def save(net, path):
    torch.save({"arch": net.arch, "lookahead": net.lookahead, "feature_version": net.feature_version,
                "state": net.state_dict()}, path)


def lift(net, feature_version):
    """The same network reading a later feature version's frames, unchanged in output.

    Version 2's first bands are version 1's, bit for bit (BandFrontend), so a version-1 network
    reads version-2 frames exactly once its first layer weighs the added bands by zero. That
    lets networks of both versions form one ensemble on one front end.
    """
    if feature_version == net.feature_version:
        return net
    if (net.feature_version, feature_version) != (1, 2):
        raise ValueError(f"cannot lift features {net.feature_version} to {feature_version}")
    wide = OnsetNet(net.arch, lookahead=net.lookahead, feature_version=feature_version)
    state = {k: v.clone() for k, v in net.state_dict().items()}
    extra = wide.bands - net.bands
    state["mean"] = torch.cat([state["mean"], torch.zeros(extra)])
    state["scale"] = torch.cat([state["scale"], torch.ones(extra)])
    w = state["convs.0.weight"]  # [out, in, kernel]
    state["convs.0.weight"] = torch.cat([w, torch.zeros(w.shape[0], extra, w.shape[2])], 1)
    wide.load_state_dict(state)
    wide.eval()
    return wide


def on_common_features(nets):
    """The networks, those on older features lifted to the newest version among them."""
    newest = max(n.feature_version for n in nets)
    return [lift(n, newest) for n in nets]


def load_ensemble(paths):
    """The networks saved at these paths (a list, or comma-separated), on their common features."""
    paths = paths.split(",") if isinstance(paths, str) else paths
    return on_common_features([load(p) for p in paths])


def load(path):
    """A network saved by save() (or a bare state dict of the default ARCH)."""
    blob = torch.load(path)
    arch, state = (blob["arch"], blob["state"]) if "arch" in blob else (ARCH, blob)
    net = OnsetNet(arch, lookahead=blob.get("lookahead", LOOKAHEAD) if "arch" in blob else LOOKAHEAD,
                   feature_version=blob.get("feature_version", 1) if "arch" in blob else 1)
    net.load_state_dict(state)
    net.eval()
    return net
