#!/usr/bin/python3
"""Render a drum-transcription corpus from General MIDI songs with real drum kits.
(Adapted for vdrum's benchmark from the team's reference bench corpus.py.)

For every (song, kit) pair it writes, under OUT/<kit>/:
  <song>.drums.flac   the drum part alone (stereo, 44.1 kHz)
  <song>.mix.flac     the drum part with the song's other instruments
  <song>.acc.flac     the song's other instruments alone, at their level in the mix (no drum
                      is struck: every note made of it is false)
  <song>.tsv          ground truth: time_s, gm_note, velocity, class, of the notes the kit
                      sounds (a Hydrogen kit with no instrument for a note, nor for its
                      FALLBACK, stays silent there: BJA_Pacific has no high tom, so its
                      songs' notes 48 and 50 are no hits to find)
Kits are General MIDI soundfonts (rendered with fluidsynth) or Hydrogen drum kits
(multi-sampled recordings of real drums, rendered here with velocity layers and
hi-hat choke). Everything is deterministic for a given song, kit and seed.

With --stems (Hydrogen kits only) it also writes <song>.mics.flac: eight channels, one
"microphone" each for kick, snare, hi-hat, high tom, mid tom, floor tom, crash and ride,
each hearing the other drums at -18 dB and 1.5 ms later (bleed), as a multi-mic recording does.

usage: corpus.py OUT SPLIT.json [--only KIT] [--stems]
       corpus.py OUT --eval DEV_SPLIT.json [--skip-songs M] [--max-songs N] [--kits K1,K2,...]
--eval renders the held-out material: the openmsx songs NOT in DEV_SPLIT.json (sorted, past
the first M, then the first N; 0 = all) with kits never used in development (default
EVAL_KITS). --skip-songs 8 gives the songs that the bench's own corpus (--max-songs 8) leaves
out: a second held-out set for a rule made after the first one was seen.
"""
import json, os, subprocess, sys, tempfile, xml.etree.ElementTree as ET
import mido, numpy as np, soundfile as sf

SR = 44100
SF2 = {"FluidR3": "/usr/share/sounds/sf2/FluidR3_GM.sf2",
       "TimGM6mb": "/usr/share/sounds/sf2/TimGM6mb.sf2",
       "MuseScore": "/usr/share/sounds/sf3/MuseScore_General.sf3"}
H2 = "/usr/share/hydrogen/data/drumkits"
SONGS = "/usr/share/games/openttd/baseset/openmsx"

CLASS = {}
for n in (35, 36): CLASS[n] = "KD"
for n in (37, 38, 40): CLASS[n] = "SD"
for n in (42, 44): CLASS[n] = "HHC"
CLASS[46] = "HHO"
for n in (41, 43, 45, 47, 48, 50): CLASS[n] = "TT"
for n in (49, 52, 55, 57): CLASS[n] = "CY"
for n in (51, 53, 59): CLASS[n] = "RD"


def drum_notes(mid):
    """(time_s, note, velocity) of every note-on on MIDI channel 10."""
    t, out = 0.0, []
    for msg in mid:
        t += msg.time
        if msg.type == "note_on" and msg.channel == 9 and msg.velocity > 0:
            out.append((t, msg.note, msg.velocity))
    return out


def split_midi(path, tmp):
    """Write drums-only and accompaniment-only copies of a MIDI file."""
    m = mido.MidiFile(path)
    res = {}
    for part, keep in (("drums", lambda c: c == 9), ("acc", lambda c: c != 9)):
        o = mido.MidiFile(type=m.type, ticks_per_beat=m.ticks_per_beat)
        for tr in m.tracks:
            nt, carry = mido.MidiTrack(), 0
            for msg in tr:
                if hasattr(msg, "channel") and not keep(msg.channel):
                    carry += msg.time
                    continue
                nt.append(msg.copy(time=msg.time + carry)); carry = 0
            o.tracks.append(nt)
        res[part] = os.path.join(tmp, part + ".mid"); o.save(res[part])
    return m, res


def fluid(sf2, mid, wav, gain=0.5):
    subprocess.run(["fluidsynth", "-ni", "-q", "-g", str(gain), "-r", str(SR), "-F", wav, sf2, mid],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    x, sr = sf.read(wav, dtype="float32", always_2d=True)
    assert sr == SR
    return x


def gm_of(name):
    n = name.lower()
    if "kick" in n or "bass drum" in n or "bassdrum" in n: return 36
    if "clap" in n: return 39
    if "side stick" in n or n.strip() == "stick" or "rim click" in n or "click" in n: return 37
    if "snare" in n: return 40 if "rim" in n else 38
    if "hat" in n or "hh" in n.split():
        if "pedal" in n: return 44
        if "open" in n or "op " in n or "semi" in n: return 46
        if "closed" in n or "close" in n: return 42
        return None
    if "tom" in n:
        if "floor" in n or "low" in n: return 41
        if "mid" in n or "2" in n: return 45
        if "hi" in n or "1" in n: return 48
        return 45
    if "ride" in n: return 53 if ("bell" in n or "cup" in n) else 51
    if "china" in n: return 52
    if "splash" in n: return 55
    if "crash" in n: return 49
    if "cowbell" in n: return 56
    return None


FALLBACK = {35: 36, 40: 38, 43: 41, 47: 45, 50: 48, 57: 49, 52: 49, 55: 49, 59: 51, 53: 51, 44: 42, 46: 42, 37: 38}


_KITS = {}


def h2kit(name):
    if name not in _KITS: _KITS.clear(); _KITS[name] = H2Kit(name)
    return _KITS[name]


class H2Kit:
    def __init__(self, name):
        root = os.path.join(H2, name)
        r = ET.parse(os.path.join(root, "drumkit.xml")).getroot()
        ns = r.tag.split("}")[0] + "}" if r.tag.startswith("{") else ""
        self.inst = {}
        for i in r.iter(ns + "instrument"):
            nm = i.findtext(ns + "name") or ""
            gm = gm_of(nm)
            if gm is None or gm in self.inst: continue
            layers = []
            # Old kits (Millo-Drums_v.1) name one sample on the instrument itself, with no <layer>.
            for l in list(i.iter(ns + "layer")) or [i]:
                fn = l.findtext(ns + "filename")
                if not fn: continue
                p = os.path.join(root, fn)
                if not os.path.exists(p): continue
                x, sr = sf.read(p, dtype="float32", always_2d=True)
                if x.shape[1] == 1: x = np.repeat(x, 2, axis=1)
                if sr != SR:
                    idx = np.arange(0, len(x) - 1, sr / SR)
                    x = np.stack([np.interp(idx, np.arange(len(x)), x[:, c]) for c in range(2)], 1).astype("float32")
                layers.append((float(l.findtext(ns + "min") or 0), float(l.findtext(ns + "max") or 1),
                               float(l.findtext(ns + "gain") or 1), x))
            if not layers: continue
            pl = float(i.findtext(ns + "pan_L") or 1); pr = float(i.findtext(ns + "pan_R") or 1)
            self.inst[gm] = (layers, np.array([pl, pr], dtype="float32"), float(i.findtext(ns + "volume") or 1))
        if not self.inst:
            raise SystemExit(f"corpus.py: no playable sample in the kit {name}")

    def voice(self, note):
        while note not in self.inst and note in FALLBACK: note = FALLBACK[note]
        return self.inst.get(note)

    def render(self, notes, length):
        n = int(length * SR) + SR * 4
        out = np.zeros((n, 2), dtype="float32")
        ohat = np.zeros((n, 2), dtype="float32")  # open hi-hat, choked by closed/pedal hits
        for t, note, vel in notes:
            v = self.voice(note)
            if v is None: continue
            layers, pan, vol = v
            vv = vel / 127.0
            lay = [l for l in layers if l[0] <= vv <= l[1]] or [min(layers, key=lambda l: abs((l[0] + l[1]) / 2 - vv))]
            mn, mx, gain, x = lay[0]
            s = int(round(t * SR))
            if s >= n: continue
            if note in (42, 44):
                e = min(n, s + 441)
                ohat[s:e] *= np.linspace(1, 0, e - s, dtype="float32")[:, None]
                ohat[e:] = 0
            seg = x * (gain * vol * vv) * pan
            e = min(n, s + len(seg))
            (ohat if note == 46 else out)[s:e] += seg[: e - s]
        return out + ohat


MICS = [(35, 36), (37, 38, 40), (42, 44, 46), (48, 50), (45, 47), (41, 43), (49, 52, 55, 57), (51, 53, 59)]


def render_mics(kit, notes, length):
    stems = [kit.render([n for n in notes if n[1] in g], length).mean(axis=1) for g in MICS]
    total = np.sum(stems, axis=0)
    d = int(0.0015 * SR)
    out = []
    for s in stems:
        bleed = np.concatenate([np.zeros(d, dtype="float32"), (total - s)[:-d]])
        out.append(s + bleed * 10 ** (-18 / 20))
    return np.stack(out, axis=1)


def sounding(kit, notes):
    """The notes the kit plays: a soundfont plays them all, a Hydrogen kit those it has a voice for."""
    return notes if kit in SF2 else [n for n in notes if h2kit(kit).voice(n[1]) is not None]


def write_truth(song, kit, out_dir, notes=None):
    if notes is None: notes = drum_notes(mido.MidiFile(os.path.join(SONGS, song + ".mid")))
    with open(os.path.join(out_dir, song + ".tsv"), "w") as f:
        for t, note, vel in sounding(kit, notes):
            f.write(f"{t:.6f}\t{note}\t{vel}\t{CLASS.get(note, 'other')}\n")


def render_pair(song, kit, out_dir, seed, stems=False):
    rng = np.random.default_rng(seed)
    with tempfile.TemporaryDirectory() as tmp:
        m, parts = split_midi(os.path.join(SONGS, song + ".mid"), tmp)
        notes = drum_notes(m)
        if kit in SF2:
            drums = fluid(SF2[kit], parts["drums"], os.path.join(tmp, "d.wav"))
            acc = fluid(SF2[kit], parts["acc"], os.path.join(tmp, "a.wav"))
            ratio = 1.0
        else:
            drums = h2kit(kit).render(notes, m.length)
            acc = fluid(SF2["FluidR3"], parts["acc"], os.path.join(tmp, "a.wav"))
            rd = np.sqrt(np.mean(drums ** 2) + 1e-12); ra = np.sqrt(np.mean(acc ** 2) + 1e-12)
            ratio = None
            drums *= (ra / rd) * 10 ** (rng.uniform(-3, 3) / 20)
    n = max(len(drums), len(acc))
    drums = np.pad(drums, ((0, n - len(drums)), (0, 0))); acc = np.pad(acc, ((0, n - len(acc)), (0, 0)))
    mix = drums + acc
    peak = max(np.abs(mix).max(), np.abs(drums).max(), 1e-6)
    g = 0.89 / peak
    os.makedirs(out_dir, exist_ok=True)
    sf.write(os.path.join(out_dir, song + ".drums.flac"), drums * g, SR, subtype="PCM_16")
    if stems and kit not in SF2:
        mics = render_mics(h2kit(kit), notes, m.length)
        sf.write(os.path.join(out_dir, song + ".mics.flac"), mics * (0.89 / max(np.abs(mics).max(), 1e-6)), SR, subtype="PCM_16")
    sf.write(os.path.join(out_dir, song + ".mix.flac"), mix * g, SR, subtype="PCM_16")
    sf.write(os.path.join(out_dir, song + ".acc.flac"), acc * g, SR, subtype="PCM_16")
    write_truth(song, kit, out_dir, notes)


def write_accompaniment(out_dir, song):
    """<song>.acc.flac of a corpus rendered before it was written: the mix less the drums, exactly
    the accompaniment at its level in the mix (both files hold the same drums, 16-bit)."""
    path = os.path.join(out_dir, song + ".acc.flac")
    if os.path.exists(path): return
    mix, _ = sf.read(os.path.join(out_dir, song + ".mix.flac"), dtype="int16")
    drums, _ = sf.read(os.path.join(out_dir, song + ".drums.flac"), dtype="int16")
    acc = np.clip(mix.astype(np.int32) - drums.astype(np.int32), -32768, 32767).astype(np.int16)
    sf.write(path, acc, SR, subtype="PCM_16")


# Kits kept apart from development: the MuseScore soundfont and Hydrogen kits not in the dev split.
EVAL_KITS = ["MuseScore", "The Black Pearl 1.0", "BJA_Pacific", "ForzeeStereo", "Millo-Drums_v.1"]


def eval_split(dev, max_songs, kits, skip_songs=0):
    songs = sorted(f[:-4] for f in os.listdir(SONGS) if f.endswith(".mid") and f[:-4] not in dev["songs"])[skip_songs:]
    if max_songs: songs = songs[:max_songs]
    kits = kits or EVAL_KITS
    leak = [k for k in kits if k in dev["kits"]]
    if leak: sys.exit("corpus.py: development kits in the evaluation: " + ", ".join(leak))
    return {"kits": kits, "songs": songs}


def arg(name, default=None):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def main():
    out = sys.argv[1]
    if "--eval" in sys.argv:
        kits = [k for k in (arg("--kits") or "").split(",") if k]
        split = eval_split(json.load(open(arg("--eval"))), int(arg("--max-songs", "0")), kits, int(arg("--skip-songs", "0")))
    else:
        split = json.load(open(sys.argv[2]))
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "split.json"), "w") as f: json.dump(split, f, indent=1)
    only = arg("--only")
    stems = "--stems" in sys.argv
    for kit in split["kits"]:
        if only and kit != only: continue
        for i, song in enumerate(split["songs"]):
            d = os.path.join(out, kit.replace(" ", "_"))
            done = os.path.exists(os.path.join(d, song + ".tsv"))
            if done and (not stems or kit in SF2 or os.path.exists(os.path.join(d, song + ".mics.flac"))):
                write_truth(song, kit, d)  # a corpus rendered before the truth left silent notes out
                write_accompaniment(d, song)
                continue
            render_pair(song, kit, d, seed=i * 7919 + len(kit), stems=stems)
            print(kit, song, flush=True)


if __name__ == "__main__":
    main()
