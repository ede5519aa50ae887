#!/usr/bin/python3
"""Real-time factor of percussion-detect bundles side by side (one model against another).

usage: bench/compare_speed.py LV2_DIR [LV2_DIR...] [--corpus DIR] [--block 256] [--repeats 2] [--same-notes] [-c SYMBOL VALUE]...
       bench/compare_speed.py --transcribe VDRUM_TRANSCRIBE [VDRUM_TRANSCRIBE...] [--corpus DIR] [--repeats 2] [--same-notes]
Each LV2_DIR holds a percussion-detect.lv2 (a copy of build/lv2 with another onset_net.txt, say).
Every file of the corpus goes through build/bench/vdrum-lv2-bench once per bundle, the bundles
in turn file by file, so a busy machine slows them alike; the factor is audio seconds over the
CPU seconds spent in run(), summed over all files and repeats (`-c lookahead 1`: Render). With --transcribe the arguments
are vdrum-transcribe binaries (two builds, say), each run as `BIN FILE --tsv -o OUT -q` and timed
by its process CPU time, decoding and model loading included, as run_bench.py times it. With
--same-notes, a change meant to leave the hits alone (a faster front end, say) is checked too:
every bundle or binary must write the first one's notes for every file.
"""
import argparse, glob, json, os, sys, tempfile

import soundfile

from run_bench import run, child_cpu  # the same runner: a failing host ends with its stderr

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bundles", nargs="+", help="directories to use as LV2_PATH (with --transcribe: vdrum-transcribe binaries)")
    ap.add_argument("--transcribe", action="store_true", help="compare vdrum-transcribe binaries, not bundles")
    ap.add_argument("--corpus", default=os.path.expanduser("~/.cache/vdrum-bench/eval"))
    ap.add_argument("--host", default=os.path.join(ROOT, "build", "bench", "vdrum-lv2-bench"))
    ap.add_argument("--block", type=int, default=256)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--same-notes", action="store_true", help="fail unless every bundle writes the same notes")
    ap.add_argument("-c", nargs=2, action="append", default=[], metavar=("SYMBOL", "VALUE"), help="a control of the plugin")
    a = ap.parse_args()
    files = sorted(glob.glob(os.path.join(a.corpus, "*", "*.flac")))
    if not files:
        sys.exit(f"compare_speed: no .flac files under {a.corpus}/*/ (bench/run_bench.py renders them)")
    for d in a.bundles:
        if a.transcribe and not os.access(d, os.X_OK):
            sys.exit(f"compare_speed: {d} is not an executable")
        if not a.transcribe and not os.path.isdir(os.path.join(d, "percussion-detect.lv2")):
            sys.exit(f"compare_speed: {d} has no percussion-detect.lv2")

    def timed(d, f, out):  # (audio seconds, CPU seconds)
        if a.transcribe:
            c0 = child_cpu()
            run([d, f, "--tsv", "-o", out, "-q"])
            return soundfile.info(f).duration, child_cpu() - c0
        controls = [x for symbol, value in a.c for x in ("-c", symbol, value)]
        j = json.loads(run([a.host, f, "-o", out, "-b", str(a.block)] + controls, env=dict(os.environ, LV2_PATH=d)))
        return j["seconds"], j["cpu_s"]

    totals = {d: [0.0, 0.0] for d in a.bundles}
    differ = set()
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "notes.tsv")
        for _ in range(a.repeats):
            for f in files:
                notes = {}
                for d in a.bundles:
                    audio_s, cpu_s = timed(d, f, out)
                    totals[d][0] += audio_s
                    totals[d][1] += cpu_s
                    notes[d] = open(out).read()
                for d in a.bundles[1:]:
                    if notes[d] != notes[a.bundles[0]]:
                        differ.add((f, d))
    for d, (audio_s, cpu_s) in totals.items():
        how = "vdrum-transcribe" if a.transcribe else f"at {a.block}-frame blocks"
        print(f"{d}: {len(files)} files x {a.repeats} {how}: {audio_s / cpu_s:.0f}x real time")
    if a.same_notes:
        for d in a.bundles[1:]:
            n = len({f for f, e in differ if e == d})
            print(f"{d}: notes differ from {a.bundles[0]}'s in {n} of {len(files)} files")
        if differ:
            sys.exit(1)


if __name__ == "__main__":
    main()
