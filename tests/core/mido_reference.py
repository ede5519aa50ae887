#!/usr/bin/python3
"""What python3-mido reads from each Standard MIDI File of a folder, as reference data
for test_smf_mido.

usage: mido_reference.py SONG_DIR OUT_DIR
For every SONG.mid writes OUT_DIR/SONG.tsv: a header line
  '# format tracks ticks_per_beat length_s'
then one line per note-on with velocity > 0, in mido's merged order:
  time_s <TAB> channel <TAB> note <TAB> velocity
"""
import glob, os, sys
import mido

src, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
songs = sorted(glob.glob(os.path.join(src, "*.mid")))
if not songs:
    sys.exit(f"no .mid files in {src}")
for path in songs:
    m = mido.MidiFile(path)
    t, rows = 0.0, []
    for msg in m:
        t += msg.time
        if msg.type == "note_on" and msg.velocity > 0:
            rows.append(f"{t:.9f}\t{msg.channel}\t{msg.note}\t{msg.velocity}")
    name = os.path.splitext(os.path.basename(path))[0]
    with open(os.path.join(out, name + ".tsv"), "w") as f:
        f.write(f"# {m.type} {len(m.tracks)} {m.ticks_per_beat} {m.length:.9f}\n")
        f.write("\n".join(rows) + ("\n" if rows else ""))
print(f"mido reference for {len(songs)} songs in {out}")
