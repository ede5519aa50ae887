"""Load a rendered corpus (KIT/SONG.{drums,mix}.flac + SONG.tsv) as feature/label arrays."""
import glob
import json
import os

import numpy as np

import dataset
import kit_playable


def load(corpus_dir, kits, tool, cache_dir, kinds=("drums", "mix")):
    """Items of the corpus; a hit the kit has no sound for (ElectricEmpireKit has no toms
    and no cymbals) is no label: the network cannot hear it."""
    items = []  # dicts: kit, song, kind, x [T, BANDS], y [T, C], tsv, playable
    recipes_path = os.path.join(corpus_dir, "kits.json")
    recipes = json.load(open(recipes_path)) if os.path.exists(recipes_path) else {}
    for kit in kits:
        playable = kit_playable.recipe_notes(recipes[kit]) if kit in recipes else kit_playable.kit_notes(kit)
        for tsv in sorted(glob.glob(os.path.join(corpus_dir, kit, "*.tsv"))):
            song = os.path.basename(tsv)[:-4]
            hits = dataset.onsets(tsv, playable)
            for kind in kinds:
                audio = os.path.join(corpus_dir, kit, f"{song}.{kind}.flac")
                if not os.path.exists(audio):
                    continue
                x = dataset.features(tool, audio, cache_dir)
                items.append({"kit": kit, "song": song, "kind": kind, "x": x, "playable": playable,
                              "y": dataset.labels(hits, len(x)), "tsv": tsv, "audio": audio})
    return items


def load_negatives(noise_dir, tool, cache_dir):
    """render_noise.py's files: sound in which no drum is struck (every frame a negative)."""
    items = []
    for audio in sorted(glob.glob(os.path.join(noise_dir, "*.flac"))):
        x = dataset.features(tool, audio, cache_dir)
        items.append({"kit": "noise", "song": os.path.basename(audio)[:-5], "kind": "drums", "x": x, "negative": True,
                      "y": dataset.labels([], len(x)), "tsv": audio[:-5] + ".tsv", "audio": audio})
    return items


def augmented_kits(aug_dir, without=None, no_synth=()):
    """Kits of a render_kits.py corpus that never use the development kit `without` (a kit or
    a list of kits), nor the synthesiser for the pieces in no_synth ("toms", "kick", ...)."""
    recipes = json.load(open(os.path.join(aug_dir, "kits.json")))
    without = {without} if isinstance(without, str) else set(without or ())
    out = []
    for name, r in sorted(recipes.items()):
        sources = {v[key] for v in r.values() if isinstance(v, dict) for key in ("source", "source2") if key in v}
        if not sources & without and all(r[role]["source"] != "synth" for role in no_synth):
            out.append(name)
    return out


def held_songs(split, every=3):
    """Dev songs a fold also leaves out (every third, sorted), so that its validation sees
    songs it never heard as well as a kit: a network that learns the dev songs' grooves
    then looks no better than it is."""
    return set(sorted(split["songs"])[::every])


def without_songs(items, songs):
    """Items not of these corpus songs, nor augmented-kit excerpts of unknown dev songs."""
    return [it for it in items if it["song"] not in songs and not (it.get("augmented") and it["song"] == "song")]
