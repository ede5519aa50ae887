"""Which General MIDI drum notes a kit really sounds, so that silent hits are no labels.

The renderers (bench/corpus.py, render_kits.py) play a note a kit lacks with a substitute
(corpus.FALLBACK: a mid tom for a low-mid tom...) or not at all.
"""
import functools
import os
import xml.etree.ElementTree as ET

import render_corpus as rc

ROLE_NOTES = {"kick": [35, 36], "snare": [37, 38, 40], "hihat": [42, 44, 46],
              "toms": [41, 43, 45, 47, 48, 50], "crash": [49, 52, 55, 57], "ride": [51, 53, 59]}


def _closure(own):
    out = set()
    for n in range(128):
        m = n
        while m not in own and m in rc.FALLBACK:
            m = rc.FALLBACK[m]
        if m in own:
            out.add(n)
    return out


@functools.lru_cache(maxsize=None)
def kit_notes(kit):
    """Notes a corpus kit plays (a soundfont plays all of them)."""
    if kit in rc.SF2:
        return frozenset(range(128))
    root = os.path.join(rc.H2, kit.replace("_", " ") if not os.path.isdir(os.path.join(rc.H2, kit)) else kit)
    r = ET.parse(os.path.join(root, "drumkit.xml")).getroot()
    ns = r.tag.split("}")[0] + "}" if r.tag.startswith("{") else ""
    own = set()
    for i in r.iter(ns + "instrument"):
        gm = rc.gm_of(i.findtext(ns + "name") or "")
        files = [l.findtext(ns + "filename") for l in list(i.iter(ns + "layer")) or [i]]
        if gm is not None and any(f and os.path.exists(os.path.join(root, f)) for f in files):
            own.add(gm)
    return frozenset(_closure(own))


def recipe_notes(recipe):
    """Notes a render_kits.py kit plays, from its recipe (the source of each piece)."""
    out = set()
    for role, notes in ROLE_NOTES.items():
        src = recipe[role]["source"]
        have = range(128) if src == "synth" else kit_notes(src)
        out.update(n for n in notes if n in have)
    return frozenset(out)
