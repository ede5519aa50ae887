"""Write an OnsetNet as the text model format read by OnsetNetwork::parse()
(plugins/dsp/model/README.md describes it)."""
import numpy as np

import dataset
import evaluate
from model import FLOOR_DB

# Bands (Hz) whose energy gives each class's velocity.
VELOCITY_HZ = [(30, 150), (150, 5000), (5000, 16000), (5000, 16000), (5000, 16000),
               (60, 1000), (60, 1000), (40, 800), (3000, 16000), (3000, 16000)]


def band_centres_hz():
    """Centre frequencies of BandFrontend's mel bands (30 Hz .. 16 kHz)."""
    mel = lambda hz: 2595.0 * np.log10(1.0 + hz / 700.0)
    inv = lambda m: 700.0 * (10 ** (m / 2595.0) - 1.0)
    lo, hi = mel(30.0), mel(16000.0)
    return [inv(lo + (hi - lo) * (b + 1) / (dataset.BANDS + 1)) for b in range(dataset.BANDS)]


def velocity_bands():
    c = band_centres_hz()
    out = []
    for lo, hi in VELOCITY_HZ:
        idx = [b for b, f in enumerate(c) if lo <= f <= hi]
        out.append((idx[0], idx[-1]))
    return out


def fmt(values):
    return " ".join(f"{float(v):.9g}" for v in values)


def read_line(lines, key):
    """The values of a model file's `key` line (the file as a list of lines)."""
    for line in lines:
        if line.startswith(key + " "):
            return [float(v) for v in line.split()[1:]]
    raise ValueError(f"the model has no {key} line")


def with_line(lines, key, values):
    """The model file's lines with its `key` line holding `values`: a tuned constant rewritten,
    the weights left as they are."""
    return [f"{key} {fmt(values)}" if line.startswith(key + " ") else line for line in lines]


# The optional tuned-constant lines, in the order OnsetNetwork::parse() reads them.
OPTIONAL_LINES = ("velocity_bands", "min_rise_db", "picker", "class_weights", "kick_rise_lowpass_ms")


def with_optional_line(lines, key, values_text):
    """The model file's lines with its `key` line (one of OPTIONAL_LINES) holding `values_text`,
    added in its place after the lines the parser reads before it, or rewritten there."""
    lines = [l for l in lines if not l.startswith(key + " ")]
    before = OPTIONAL_LINES[:OPTIONAL_LINES.index(key)]
    at = max(i for i, l in enumerate(lines) if l.split(" ")[0] in before)
    return lines[:at + 1] + [f"{key} {values_text}"] + lines[at + 1:]


def with_kick_rise_lowpass(lines, span_ms):
    """The lines with a `kick_rise_lowpass_ms` line (OnsetNetwork: the kick's rise gate on the
    input's low-passed peak)."""
    return with_optional_line(lines, "kick_rise_lowpass_ms", fmt([span_ms]))


def export(nets, path, thr_drums, thr_mix, offset_hops, min_rise_db=None, picker="peak"):
    """nets: one OnsetNet, or several (an ensemble, format 2: their activations are averaged);
    picker: the detector's picker the thresholds were chosen with (OnsetNetwork::Picker)."""
    nets = nets if isinstance(nets, (list, tuple)) else [nets]
    net = nets[0]
    if any(n.lookahead != net.lookahead or n.feature_version != net.feature_version for n in nets):
        raise ValueError("an ensemble's networks must share their look-ahead and features")
    lines = [f"vdrum-onset-net {1 if len(nets) == 1 else 2}", f"feature_version {net.feature_version}", f"bands {net.bands}",
             f"classes {len(dataset.CLASSES)}", f"lookahead {net.lookahead}", f"floor_db {FLOOR_DB}", f"onset_offset_hops {offset_hops:.6f}",
             "thresholds_drum_bus " + fmt(thr_drums), "thresholds_full_mix " + fmt(thr_mix),
             "velocity_bands " + " ".join(f"{a} {b}" for a, b in velocity_bands()),
             "min_rise_db " + fmt(min_rise_db if min_rise_db is not None else [evaluate.NO_MIN_RISE_DB] * len(dataset.CLASSES)),
             f"picker {picker}"]
    if len(nets) > 1:
        lines.append(f"members {len(nets)}")
    for n in nets:
        lines += ["norm_mean " + fmt(n.mean.numpy()), "norm_scale " + fmt(n.scale.numpy()), f"layers {len(n.convs)}"]
        for (cin, cout, k, d, act), conv in zip(n.spec, n.convs):
            lines.append(f"conv {cin} {cout} {k} {d} {act}")
            w = conv.weight.detach().numpy()  # [out, in, kernel]
            for o in range(cout):
                lines.append(fmt(w[o].reshape(-1)))
            lines.append(fmt(conv.bias.detach().numpy()))
    lines.append("end")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
