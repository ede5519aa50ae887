#!/usr/bin/python3
"""Train the onset network on the development corpus, pick thresholds, export the model.

usage: train.py --corpus DIR [--extra DIR] --tool build/bin/vdrum-dsp-features
                [--val-kit KIT] [--steps N] --out MODEL.txt [--report JSON]
Trains on the dev-split kits (minus --val-kit, whose songs then choose the thresholds
and report leave-one-kit-out scores). Deterministic for a given seed and thread count.
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import evaluate  # noqa: E402
import export_model  # noqa: E402
import load_corpus  # noqa: E402
import model  # noqa: E402
from model import OnsetNet  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def soft_targets(y):
    """Onset frame 1, its neighbours 0.3: near misses cost less than far ones."""
    s = y.copy()
    s[1:] = np.maximum(s[1:], 0.3 * y[:-1])
    s[:-1] = np.maximum(s[:-1], 0.3 * y[1:])
    return s


def batches(items, rng, batch, frames, reach, lookahead, aug_share=None, eq_db=0.0, negative_shares=None, set_shares=None,
            pitch_semitones=0.0, mix_crops=0.0, pitch_above_hz=0.0):
    """Endless (x, y, weighed) batches; weighed marks the crops (of --negatives) whose every frame
    weighs --negatives-weight in the loss."""
    set_shares = set_shares or {}
    lengths = np.array([len(i["x"]) for i in items], dtype=np.float64)
    negative_shares = negative_shares or {}
    neg = np.array([bool(i.get("negative")) for i in items])
    if neg.any():
        lengths_all, lengths = lengths, np.where(neg, 0.0, lengths)
    prob = lengths / lengths.sum()
    own = np.array([i.get("set") in set_shares for i in items])
    aug = np.array([bool(i.get("augmented")) for i in items]) & ~own
    base = ~aug & ~own
    if aug_share is not None and (aug.any() or own.any()) and base.any():
        # Augmented kits get this share of the batches, however many frames they have; a set
        # of its own share takes it from the dev material's, so the other sets keep theirs.
        dev_share = 1 - (aug_share if aug.any() else 0.0) - sum(set_shares.values())
        prob = np.where(aug, aug_share * prob / max(prob[aug].sum(), 1e-300), np.where(base, dev_share * prob / prob[base].sum(), 0.0))
        for name, share in set_shares.items():
            mine = np.array([i.get("set") == name for i in items])
            prob[mine] = share * lengths[mine] / lengths[mine].sum()
    if neg.any():  # each pool of negatives (render_noise.py's, render_accompaniment.py's) gets its share of the crops
        prob = (1 - sum(negative_shares.values())) * np.where(neg, 0.0, prob)
        for pool, share in negative_shares.items():
            mine = np.array([i.get("negative") == pool for i in items])
            prob[mine] = share * lengths_all[mine] / lengths_all[mine].sum()
    weighed_crop = np.array([bool(i.get("weigh_every_frame")) for i in items])
    def crop(k):
        it = items[k]
        T = len(it["x"])
        start = rng.integers(0, max(1, T - frames - reach))
        x = it["x"][start:start + frames + reach].copy()
        y = it["ys"][start + reach - lookahead:start + reach - lookahead + frames]
        return (x, y) if len(x) == frames + reach and len(y) == frames else (None, None)

    while True:
        xs, ys, ws = [], [], []
        for k in rng.choice(len(items), size=batch, p=prob):
            x, y = crop(k)
            if x is None:
                continue
            ws.append(weighed_crop[k])
            if mix_crops > 0 and rng.random() < mix_crops:
                # Another crop sounding with it, up to 12 dB under it: drums of two kits struck
                # together, one masking the other. Band energies add as powers.
                x2, y2 = crop(rng.choice(len(items), p=prob))
                if x2 is not None:
                    gain_db = rng.uniform(-12.0, 0.0)
                    x = (10.0 * np.log10(10.0 ** (x / 10.0) + 10.0 ** ((x2 + gain_db) / 10.0))).astype(np.float32)
                    y = np.maximum(y, y2)
            if pitch_semitones > 0:  # an unknown kit's tuning: every frequency scaled alike
                x = pitch_shifted(x, 2.0 ** (rng.uniform(-pitch_semitones, pitch_semitones) / 12.0), pitch_above_hz)
            # Level and colour: any gain, a tilt across the bands.
            band_index = BAND_INDEX[:x.shape[1]]
            tilt = rng.uniform(-8, 8) * (band_index * (2 / (dataset.BANDS - 1)) - 1)
            if eq_db > 0:  # an unknown kit's or room's colour: a few broad boosts and cuts
                for _ in range(3):
                    centre, width = rng.uniform(0, dataset.BANDS), rng.uniform(2, 10)
                    tilt += rng.uniform(-eq_db, eq_db) * np.exp(-0.5 * ((band_index - centre) / width) ** 2)
            x = np.maximum(x + rng.uniform(-20, 8) + tilt, -120.0)
            xs.append(x)
            ys.append(y)
        yield torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(ys)), torch.from_numpy(np.array(ws, dtype=bool))


def _mel(hz):
    return 2595.0 * np.log10(1.0 + hz / 700.0)


def _hz(mel):
    return 700.0 * (10 ** (mel / 2595.0) - 1)


def mel_band_index(hz):
    """Where a frequency lies among the short window's mel bands (0 .. BANDS - 1, fractional)."""
    return (_mel(hz) - _mel(30.0)) / ((_mel(16000.0) - _mel(30.0)) / (dataset.BANDS + 1)) - 1


# Every feature's place on the mel band scale, so a tilt or a boost colours the long window's
# bands (feature version 2) as it does the short window's bands of the same frequencies.
_LONG = np.linspace(_mel(30.0), _mel(1000.0), dataset.LONG_WINDOW_BANDS + 2)[1:-1]
BAND_INDEX = np.concatenate([np.arange(dataset.BANDS), mel_band_index(_hz(_LONG))]).astype(np.float32)


# Each feature's centre (Hz) and the mel step between its window's bands: the short window's 48
# bands, then version 2's long window's 24.
_SHORT_STEP = (_mel(16000.0) - _mel(30.0)) / (dataset.BANDS + 1)
_LONG_STEP = (_mel(1000.0) - _mel(30.0)) / (dataset.LONG_WINDOW_BANDS + 1)
SHORT_HZ = _hz(_mel(30.0) + _SHORT_STEP * np.arange(1, dataset.BANDS + 1))
LONG_HZ = _hz(_LONG)


def pitch_shifted(x, ratio, above_hz=0.0):
    """Features of the same sound with every frequency times ratio: each band reads the bands
    of its window at its centre / ratio, interpolated in dB (held at the window's edges). With
    above_hz, the bands below it keep their own values and lend none to those above."""
    out = np.empty_like(x)
    groups = [(0, SHORT_HZ, _SHORT_STEP)] + ([(dataset.BANDS, LONG_HZ, _LONG_STEP)] if x.shape[1] > dataset.BANDS else [])
    for first, hz, step in groups:
        n = len(hz)
        kept = int(np.searchsorted(hz, above_hz))
        src = np.clip((_mel(hz / ratio) - _mel(30.0)) / step - 1, kept, n - 1)
        src[:kept] = np.arange(kept)
        lo = np.floor(src).astype(int)
        hi = np.minimum(lo + 1, n - 1)
        w = (src - lo).astype(np.float32)
        block = x[:, first:first + n]
        out[:, first:first + n] = block[:, lo] * (1 - w) + block[:, hi] * w
    return out


def group_union_logp(logits):
    """log of the union probability per group, from per-class logits."""
    log_not = F.logsigmoid(-logits)
    out = []
    for g in dataset.GROUPS:
        s = log_not[..., g].sum(-1)
        out.append(torch.log1p(-torch.exp(s).clamp(max=1 - 1e-6)))
    return torch.stack(out, -1), torch.stack([log_not[..., g].sum(-1) for g in dataset.GROUPS], -1)


def activations(net, x):
    """Full-file activations aligned to frames, as the C++ streaming net gives them."""
    with torch.no_grad():
        pad = np.full((net.reach, x.shape[1]), -120.0, dtype=np.float32)
        xin = torch.from_numpy(np.concatenate([pad, x]))[None]
        p = torch.sigmoid(net(xin))[0].numpy()
    # Output t is about frame t - lookahead.
    la = net.lookahead
    return np.concatenate([p[la:], np.zeros((la, p.shape[1]), dtype=np.float32)])


def choose(items, acts, offset_hops, grid=np.arange(0.1, 0.95, 0.05)):
    """Per group threshold maximising summed F on items."""
    best = []
    for g in range(len(dataset.GROUPS)):
        scores = []
        for thr in grid:
            th = [thr] * len(dataset.GROUPS)
            c = np.zeros(3)
            for it, p in zip(items, acts):
                cc, _ = evaluate.counts(it["hits"], evaluate.pick(p, th, offset_hops, only_group=g))
                c += cc[g]
            scores.append(evaluate.fscores(c[None])[0])
        best.append(float(grid[int(np.argmax(scores))]))
    return best


def onset_offset(items, acts):
    """Timing: where in the hop the onsets are (in hops), from the hits matched on drums alone."""
    thr0 = [0.5] * 5
    offs = []
    for it, p in zip(items, acts):
        if it["kind"] == "drums":
            offs += evaluate.counts(it["hits"], evaluate.pick(p, thr0, 0.0))[1]
    return float(np.clip(-np.median(offs) / (dataset.hop() / dataset.RATE), 0.0, 0.99))


def score(items, acts, thr, offset_hops, window):
    c = np.zeros((len(dataset.GROUPS), 3))
    offs = []
    for it, p in zip(items, acts):
        cc, o = evaluate.counts(it["hits"], evaluate.pick(p, thr, offset_hops), window)
        c += cc
        offs += o
    f = evaluate.fscores(c)
    return {"F": dict(zip(evaluate.GROUP_NAMES, map(float, f))), "F3": float(f[:3].mean()), "F5": float(f.mean()),
            "median_offset_ms": float(np.median(offs) * 1000) if offs else None}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--corpus", required=True)
    ap.add_argument("--extra", default=None, help="corpus of rendered patterns (all kits are dev kits)")
    ap.add_argument("--aug", action="append", default=[],
                    help="corpus of augmented kits (render_kits.py); repeatable")
    ap.add_argument("--tool", required=True)
    ap.add_argument("--cache", default=os.path.expanduser("~/.cache/vd-feat"))
    ap.add_argument("--val-kit", default=None,
                    help="the dev kit left out and validated on; KIT,KIT leaves out kits of one family together")
    ap.add_argument("--thresholds", default=None, help="JSON report whose thresholds to ship (final run)")
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--arch", default=None, help="layers as CHANNELSxKERNELxDILATION,... (default model.ARCH)")
    ap.add_argument("--lookahead", type=int, default=model.LOOKAHEAD,
                    help="frames the network sees after a hit (3, or 4 on feature version 3, fit the live budget; more: offline only)")
    ap.add_argument("--feature-version", type=int, default=1,
                    help="BandFrontend features: 1 short window, 2 a long window below 1 kHz (offline), 3 version 1 at a 120-frame hop")
    ap.add_argument("--picker", choices=["peak", "rise"], default="peak",
                    help="the detector's picker the reports (and the exported model) assume")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--aug-no-synth", type=lambda v: [r for r in v.split(",") if r], default=[],
                    help="leave out augmented kits whose PIECES (kick,toms,...) are synthesised")
    ap.add_argument("--aug-share", type=float, default=None,
                    help="share of the batches drawn from the augmented kits (default: by frames)")
    ap.add_argument("--aug-at", action="append", default=[], metavar="DIR=SHARE",
                    help="an augmented corpus drawn at its own share of the batches, taken from the dev "
                         "material's (needs --aug-share); repeatable")
    ap.add_argument("--rare-boost", type=float, default=0.0,
                    help="positive weight of a class grows as (most frequent / its count) ** this")
    ap.add_argument("--eq-db", type=float, default=0.0,
                    help="random broad equaliser bumps of up to this many dB on every training crop")
    ap.add_argument("--pitch-semitones", type=float, default=0.0,
                    help="every training crop's frequencies scaled by a random factor of up to this many semitones either way")
    ap.add_argument("--pitch-above-hz", type=float, default=0.0,
                    help="--pitch-semitones shifts only the bands above this frequency (the kick's and bass's stay)")
    ap.add_argument("--mix-crops", type=float, default=0.0,
                    help="share of the training crops with a second crop laid over them (its hits labelled too)")
    ap.add_argument("--noise", default=None, help="render_noise.py's files: noise in which no drum is struck")
    ap.add_argument("--noise-share", type=float, default=0.05, help="share of the crops drawn from --noise")
    ap.add_argument("--negatives", default=None,
                    help="render_accompaniment.py's files: the dev songs' other instruments, in which no drum is struck")
    ap.add_argument("--negatives-share", type=float, default=0.05, help="share of the crops drawn from --negatives")
    ap.add_argument("--negatives-weight", type=float, default=1.0,
                    help="every frame of a --negatives crop weighs this much in the loss (a frame near an onset weighs 21, any other 1)")
    ap.add_argument("--hold-songs", action="store_true",
                    help="also leave out every third dev song (load_corpus.held_songs); validate on those")
    ap.add_argument("--out", required=True)
    ap.add_argument("--report", default=None)
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    rng = np.random.default_rng(a.seed)
    dataset.FEATURE_VERSION = a.feature_version
    evaluate.PICKER = a.picker
    split = json.load(open(os.path.join(HERE, "dev-split.json")))
    val_kits = a.val_kit.split(",") if a.val_kit else []
    kits = [k for k in split["kits"] if k not in val_kits]
    items = load_corpus.load(a.corpus, kits, a.tool, a.cache)
    if a.extra:
        items += load_corpus.load(a.extra, kits, a.tool, a.cache)
    set_shares = {d: float(share) for d, share in (v.rsplit("=", 1) for v in a.aug_at)}
    if set_shares and (a.aug_share is None or a.aug_share + sum(set_shares.values()) >= 1 or set(set_shares) & set(a.aug)):
        ap.error("--aug-at needs --aug-share, a set not also given to --aug, and shares that leave some to the dev material")
    for d in a.aug + list(set_shares):
        more = load_corpus.load(d, load_corpus.augmented_kits(d, val_kits, a.aug_no_synth), a.tool, a.cache)
        for it in more:
            it["augmented"], it["set"] = True, d
        items += more
    for it in load_corpus.load_negatives(a.noise, a.tool, a.cache) if a.noise else []:
        it["negative"] = "noise"
        items.append(it)
    if a.negatives:
        for it in load_corpus.load_negatives(a.negatives, a.tool, a.cache):
            it["negative"], it["weigh_every_frame"] = "accompaniment", a.negatives_weight != 1.0
            items.append(it)
    negative_shares = {pool: share for pool, share, on in (("noise", a.noise_share, a.noise), ("accompaniment", a.negatives_share, a.negatives)) if on}
    val = load_corpus.load(a.corpus, val_kits, a.tool, a.cache) if val_kits else []
    if a.hold_songs:
        held = load_corpus.held_songs(split)
        items = load_corpus.without_songs(items, held)
        val = [it for it in val if it["song"] in held]
    for it in items + val:
        it["ys"] = soft_targets(it["y"])
        it["hits"] = dataset.onsets(it["tsv"])
    print(f"train {len(items)} files {sum(len(i['x']) for i in items)} frames; val {len(val)}", flush=True)

    net = OnsetNet(model.parse_arch(a.arch) if a.arch else model.ARCH, lookahead=a.lookahead,
                   feature_version=a.feature_version)
    allx = np.maximum(np.concatenate([i["x"][::7] for i in items if not i.get("negative")]), model.FLOOR_DB)
    net.mean.copy_(torch.from_numpy(allx.mean(0)))
    net.scale.copy_(torch.from_numpy(1.0 / (allx.std(0) + 1.0)))
    opt = torch.optim.Adam(net.parameters(), lr=3e-3)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=3e-3, total_steps=a.steps, pct_start=0.1)
    counts = np.sum([i["y"].sum(0) for i in items], axis=0) + 1.0
    pos_weight = torch.from_numpy((2.0 * np.minimum((counts.max() / counts) ** a.rare_boost, 10.0)).astype(np.float32))
    print("positive weights", np.round(pos_weight.numpy(), 2).tolist(), flush=True)
    gen = batches(items, rng, 48, 256, net.reach, net.lookahead, a.aug_share, a.eq_db, negative_shares, set_shares,
                  a.pitch_semitones, a.mix_crops, a.pitch_above_hz)
    t0 = time.time()
    for step in range(a.steps):
        x, y, weighed = next(gen)
        logits = net(x)
        # Frames near any onset weigh most: there the net must tell the drums apart.
        near = F.max_pool1d(y.amax(-1, keepdim=True).transpose(1, 2), 7, 1, 3).transpose(1, 2)
        w = 1.0 + 20.0 * (near > 0).float()
        # An accompaniment alone has no drum onset to weigh, yet its attacks are where the net errs.
        w = torch.where(weighed[:, None, None], torch.full_like(w, a.negatives_weight), w)
        loss_cls = (F.binary_cross_entropy_with_logits(logits, y, pos_weight=pos_weight, reduction="none") * w).mean()
        ug, unot = group_union_logp(logits)
        yg = torch.stack([y[..., g].amax(-1) for g in dataset.GROUPS], -1)
        loss_grp = -((2.0 * yg * ug + (1 - yg) * unot) * w).mean()
        loss = loss_cls + loss_grp
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 200 == 0 or step == a.steps - 1:
            print(f"step {step} loss {loss.item():.4f} {time.time() - t0:.0f}s", flush=True)
    net.eval()
    model.save(net, a.out + ".pt")

    report = {"val_kit": a.val_kit, "steps": a.steps}
    offset = 0.5
    if val:
        acts = [activations(net, it["x"]) for it in val]
        offset = onset_offset(val, acts)
        for kind in ("drums", "mix"):
            sel = [(i, p) for i, p in zip(val, acts) if i["kind"] == kind]
            th = choose([s[0] for s in sel], [s[1] for s in sel], offset)
            report[f"thresholds_{kind}"] = th
            for w in (0.05, 0.02):
                report[f"{kind}_{int(w * 1000)}ms"] = score([s[0] for s in sel], [s[1] for s in sel], th, offset, w)
        report["onset_offset_hops"] = offset
        print(json.dumps(report, indent=1), flush=True)
    if a.thresholds:
        fixed = json.load(open(a.thresholds))
        report["thresholds_drums"] = fixed["thresholds_drums"]
        report["thresholds_mix"] = fixed["thresholds_mix"]
        report["onset_offset_hops"] = offset = fixed["onset_offset_hops"]
    export_model.export(net, a.out, report.get("thresholds_drums", [0.5] * 5), report.get("thresholds_mix", [0.5] * 5), offset,
                         picker=a.picker)
    if a.report:
        json.dump(report, open(a.report, "w"), indent=1)


if __name__ == "__main__":
    main()
