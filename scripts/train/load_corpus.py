"""Load a rendered corpus (KIT/SONG.{drums,mix}.flac + SONG.tsv) as feature/label arrays."""
import glob
import json
import os

import numpy as np

import dataset


def load(corpus_dir, kits, tool, cache_dir, kinds=("drums", "mix")):
    items = []  # dicts: kit, song, kind, x [T, BANDS], y [T, C], tsv
    for kit in kits:
        for tsv in sorted(glob.glob(os.path.join(corpus_dir, kit, "*.tsv"))):
            song = os.path.basename(tsv)[:-4]
            hits = dataset.onsets(tsv)
            for kind in kinds:
                audio = os.path.join(corpus_dir, kit, f"{song}.{kind}.flac")
                if not os.path.exists(audio):
                    continue
                x = dataset.features(tool, audio, cache_dir)
                items.append({"kit": kit, "song": song, "kind": kind, "x": x,
                              "y": dataset.labels(hits, len(x)), "tsv": tsv, "audio": audio})
    return items


def augmented_kits(aug_dir, without=None):
    """Kits of a render_kits.py corpus that never use the development kit `without`."""
    recipes = json.load(open(os.path.join(aug_dir, "kits.json")))
    out = []
    for name, r in sorted(recipes.items()):
        sources = {v["source"] for v in r.values() if isinstance(v, dict) and "source" in v}
        if without not in sources:
            out.append(name)
    return out
