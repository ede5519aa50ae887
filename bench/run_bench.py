#!/usr/bin/python3
"""vdrum's benchmark: percussion-detect on held-out songs and kits.

Renders the evaluation corpus (bench/corpus.py --eval: openmsx songs and kits never used in
development), runs every file through
  - the LV2 plugin, hosted offline through lilv (build/bench/vdrum-lv2-bench), in fixed
    256-frame blocks and in random blocks of 1..8192 frames (the notes must be identical),
  - vdrum-transcribe (its default: the offline model, 70 ms of look-ahead where the plugin's
    latency allows 512 frames, and the whole-song pass over its weak peaks),
scores both with vdrum-transcribe --score-pairs at 50 ms and 20 ms, and prints per-class F,
F3/F5, the median timing error, the real-time factor, the worst block time against its
budget and the allocations/frees/locks made inside run(). With the mixes it also runs both on
each song's accompaniment alone (corpus.py's <song>.acc.flac: no drum is struck) and prints the
notes they make of it per minute: guitars, bass, keys and voice must not become drum notes.

usage: bench/run_bench.py [--build build] [--corpus ~/.cache/vdrum-bench/eval] [--out build/bench/results]
                          [--songs 8] [--skip-songs 0] [--kits K1,K2] [--parts drums,mix] [--presets] [--render] [--seed 1]
                          [--model FILE]
--presets runs drums with "Drum bus" and mixes with "Full mix" instead of the defaults.
--render runs the plugin with its look-ahead set to Render (the offline model, the metal namer and
the note verifier, about 12200 frames of latency), as vdrum-transcribe --no-song-pass runs.
--model FILE runs vdrum-transcribe with that detector model alone: the transcribe rows are then a
candidate model's held-out figures (a live model there gives what the plugin would).
"""
import argparse, json, os, resource, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import corpus  # noqa: E402
import velocity_score  # noqa: E402
ROOT = os.path.dirname(HERE)
CLASSES = ["KD", "SD", "HH", "TT", "CY"]


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"run_bench: {' '.join(cmd)} failed: {r.stderr.strip()}")
    return r.stdout


def child_cpu():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def score(transcribe, pairs, window):
    return json.loads(run([transcribe, "--score-pairs", pairs, "--json", "--window", str(window)]))


def commonest_confusions(table, most=3):
    """(class, other class, count) of a --confusion table's largest cells between two classes."""
    cells = [(c, d, n) for c, row in table.items() for d, n in row.items() if d != "nothing" and n > 0]
    return sorted(cells, key=lambda x: -x[2])[:most]


def accompaniment_notes(split, corpus_dir, out, host, transcribe, env, preset_args, cli_args):
    """Notes per minute, in all and per class, that the plugin (256-frame blocks) and vdrum-transcribe
    make of the songs' accompaniments alone, run as the mixes are."""
    counts = {tool: dict.fromkeys(["all"] + CLASSES, 0) for tool in ("plugin", "transcribe")}
    seconds = 0.0
    for kit in split["kits"]:
        kdir = os.path.join(corpus_dir, kit.replace(" ", "_"))
        for song in split["songs"]:
            audio = os.path.join(kdir, song + ".acc.flac")
            if not os.path.exists(audio): continue
            odir = os.path.join(out, kit.replace(" ", "_"))
            est = {"plugin": os.path.join(odir, f"{song}.acc.plugin.tsv"), "transcribe": os.path.join(odir, f"{song}.acc.transcribe.tsv")}
            seconds += json.loads(run([host, audio, "-o", est["plugin"], "-b", "256"] + preset_args("mix"), env=env))["seconds"]
            run([transcribe, audio, "--tsv", "-q", "-o", est["transcribe"]] + cli_args("mix"))
            for tool, path in est.items():
                for group, notes in zip(CLASSES, velocity_score.notes(path)):
                    counts[tool][group] += len(notes); counts[tool]["all"] += len(notes)
    if not seconds: return None
    rates = {tool: {k: v * 60.0 / seconds for k, v in c.items()} for tool, c in counts.items()}
    return dict(rates, minutes=seconds / 60.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--corpus", default=os.path.expanduser("~/.cache/vdrum-bench/eval"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--songs", type=int, default=8)
    ap.add_argument("--skip-songs", type=int, default=0,
                    help="the held-out songs past the first N (8: held out B, the songs the default corpus leaves out)")
    ap.add_argument("--kits", default="")
    ap.add_argument("--parts", default="drums,mix")
    ap.add_argument("--presets", action="store_true")
    ap.add_argument("--render", action="store_true", help="the plugin's look-ahead set to Render")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--model", default=None,
                    help="vdrum-transcribe runs this detector model file alone (a candidate's held-out figures; the plugin keeps its own)")
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    out = os.path.abspath(a.out or os.path.join(build, "bench", "results"))
    transcribe = os.path.join(build, "bin", "vdrum-transcribe")
    bundle = os.path.join(build, "lv2", "percussion-detect.lv2")
    if not os.path.exists(transcribe) or not os.path.isdir(bundle):
        sys.exit(f"run_bench: build the project first (cmake -S . -B {a.build} && cmake --build {a.build} -j2)")

    # The offline host: a small CMake project of its own.
    host_build = os.path.join(build, "bench")
    run(["cmake", "-S", HERE, "-B", host_build, "-DCMAKE_BUILD_TYPE=RelWithDebInfo"])
    run(["cmake", "--build", host_build, "-j2"])
    host = os.path.join(host_build, "vdrum-lv2-bench")

    # The kits and songs to score; a corpus rendered before holds its own songs (--songs and
    # --skip-songs must name them) and whatever kits were rendered into it.
    wanted = corpus.eval_split(json.load(open(os.path.join(ROOT, "scripts", "train", "dev-split.json"))),
                               a.songs, [k for k in a.kits.split(",") if k], a.skip_songs)
    split_path = os.path.join(a.corpus, "split.json")
    have = json.load(open(split_path)) if os.path.exists(split_path) else None
    if have and have["songs"] != wanted["songs"]:
        sys.exit(f"run_bench: {a.corpus} holds other songs than --songs {a.songs} --skip-songs {a.skip_songs} name; "
                 "pass another --corpus")
    missing = [k for k in wanted["kits"] if not have or k not in have["kits"]]
    # corpus.py writes the kits it renders into split.json: name those the corpus has too. It
    # runs every time, since it also writes the truth of a corpus rendered by an older version.
    kits = (have["kits"] if have else []) + missing
    cmd = ["/usr/bin/python3", os.path.join(HERE, "corpus.py"), a.corpus, "--eval",
           os.path.join(ROOT, "scripts", "train", "dev-split.json"), "--max-songs", str(a.songs),
           "--skip-songs", str(a.skip_songs), "--kits", ",".join(kits)]
    if missing:
        print("rendering the evaluation corpus into", a.corpus, file=sys.stderr)
    subprocess.run(cmd, check=True)
    split = wanted

    env = dict(os.environ, LV2_PATH=os.path.join(build, "lv2"))

    def preset_args(part):  # the plugin host's
        return (["-p", "Drum bus" if part == "drums" else "Full mix"] if a.presets else []) + (["-c", "lookahead", "1"] if a.render else [])

    def cli_args(part):  # vdrum-transcribe's
        return ((["--preset", "drum_bus" if part == "drums" else "full_mix"] if a.presets else []) +
                (["--model", os.path.abspath(a.model)] if a.model else []))
    parts = a.parts.split(",")
    pairs = {(tool, part): [] for tool in ("plugin", "transcribe") for part in parts}
    worst = None
    stats = {"audio_s": 0.0, "plugin_cpu_s": 0.0, "worst_block_us": 0.0, "worst_block_budget_us": 0.0,
             "p999_block_us": 0.0, "worst_unpreempted_block_us": 0.0, "preempted_blocks": 0, "blocks": 0, "allocs": 0, "frees": 0, "locks": 0, "latency_frames": None, "random_block_mismatches": 0,
             "files": 0, "transcribe_cpu_s": 0.0, "sequence_ok": True}
    for kit in split["kits"]:
        kdir = os.path.join(a.corpus, kit.replace(" ", "_"))
        for song in split["songs"]:
            ref = os.path.join(kdir, song + ".tsv")
            if not os.path.exists(ref): continue
            for part in parts:
                audio = os.path.join(kdir, f"{song}.{part}.flac")
                odir = os.path.join(out, kit.replace(" ", "_"))
                os.makedirs(odir, exist_ok=True)
                est_plugin = os.path.join(odir, f"{song}.{part}.plugin.tsv")
                est_random = os.path.join(odir, f"{song}.{part}.plugin_random.tsv")
                est_cli = os.path.join(odir, f"{song}.{part}.transcribe.tsv")
                preset = preset_args(part)
                s = json.loads(run([host, audio, "-o", est_plugin, "-b", "256"] + preset, env=env))
                r = json.loads(run([host, audio, "-o", est_random, "-B", "8192", "-s", str(a.seed)] + preset, env=env))
                if open(est_plugin).read() != open(est_random).read(): stats["random_block_mismatches"] += 1
                for k in (s, r):
                    stats["allocs"] += k["allocs_in_run"]; stats["frees"] += k["frees_in_run"]; stats["locks"] += k["locks_in_run"]
                    stats["sequence_ok"] &= k["sequence_ok"]
                stats["audio_s"] += s["seconds"]; stats["plugin_cpu_s"] += s["cpu_s"]
                if s["worst_block_us"] > stats["worst_block_us"]:
                    stats["worst_block_us"] = s["worst_block_us"]; stats["worst_block_budget_us"] = s["worst_block_budget_us"]
                stats["p999_block_us"] = max(stats["p999_block_us"], s["p999_block_us"])
                if s["worst_unpreempted_block_us"] > stats["worst_unpreempted_block_us"]:
                    stats["worst_unpreempted_block_us"] = s["worst_unpreempted_block_us"]
                    worst = (audio, preset, s["worst_block_index"])
                stats["preempted_blocks"] += s["preempted_blocks"]; stats["blocks"] += s["blocks"]
                stats["latency_frames"] = s["latency_frames"]
                cli_preset = cli_args(part)
                c0 = child_cpu()
                run([transcribe, audio, "--tsv", "-q", "-o", est_cli] + cli_preset)
                stats["transcribe_cpu_s"] += child_cpu() - c0
                stats["files"] += 1
                pairs[("plugin", part)].append(f"{ref}\t{est_plugin}")
                pairs[("transcribe", part)].append(f"{ref}\t{est_cli}")
            print(f"  {kit} {song}", file=sys.stderr, flush=True)

    acc_notes = accompaniment_notes(split, a.corpus, out, host, transcribe, env, preset_args, cli_args) if "mix" in parts else None

    if worst:  # a block that is slow again on a second run is the plugin's; one that is not, the machine's
        again = json.loads(run([host, worst[0], "-o", os.devnull, "-b", "256"] + worst[1], env=env))
        stats.update(worst_block_file=worst[0], worst_block_index=worst[2], worst_block_again_us=again["worst_unpreempted_block_us"],
                     worst_block_again_index=again["worst_block_index"])
    results = {"split": split, "presets": a.presets, "stats": stats, "scores": {}, "accompaniment_notes_per_min": acc_notes}
    for (tool, part), rows in pairs.items():
        if not rows: continue
        pf = os.path.join(out, f"pairs.{tool}.{part}.tsv")
        with open(pf, "w") as f: f.write("\n".join(rows) + "\n")
        results["scores"][f"{tool}.{part}"] = {"50ms": score(transcribe, pf, 0.05), "20ms": score(transcribe, pf, 0.02),
                                               "velocity": velocity_score.median_correlations([pf])}
    with open(os.path.join(out, "results.json"), "w") as f: json.dump(results, f, indent=1)

    print(f"\nEvaluation: {len(split['songs'])} songs x {len(split['kits'])} kits ({', '.join(split['kits'])}), "
          f"{stats['files']} files, {stats['audio_s'] / 60:.1f} min of audio; presets: {'Drum bus / Full mix' if a.presets else 'defaults'}; "
          f"plugin look-ahead: {'Render' if a.render else 'Live'}")
    for window in ("50ms", "20ms"):
        print(f"\nF per class at {window}")
        print(f"{'run':<18}" + "".join(f"{c:>7}" for c in CLASSES) + f"{'F3':>7}{'F5':>7}{'onsets':>7}{'med ms':>8}{'|med| ms':>9}")
        for key, sc in results["scores"].items():
            s = sc[window]
            print(f"{key:<18}" + "".join(f"{s[c]['f']:>7.3f}" for c in CLASSES) +
                  f"{s['f3']:>7.3f}{s['f5']:>7.3f}{s['any_f']:>7.3f}{s['median_offset_ms']:>8.2f}{s['median_abs_offset_ms']:>9.2f}")
    print("\nF per detected sound at 50ms (a ride named a crash, an open hi-hat named a closed one, is wrong here)")
    sounds = list(next(iter(results["scores"].values()))["50ms"]["sounds"])
    print(f"{'run':<18}" + "".join(f"{c:>13}" for c in sounds))
    for key, sc in results["scores"].items():
        cells = [sc["50ms"]["sounds"][c] for c in sounds]
        print(f"{key:<18}" + "".join(f"{c['f']:>13.3f}" if c["n_ref"] or c["n_est"] else f"{'-':>13}" for c in cells))
    print("\nthe commonest confusions at 50ms (vdrum-transcribe --confusion): a missed hit by the other class named"
          " nearest, a false note by the other class struck nearest")
    for key, sc in results["scores"].items():
        print(f"{key:<18}" + "; ".join(f"{w} {c} {how} {d} {n}" for w, how, table in (("missed", "as", "missed_as"), ("false", "on", "false_at"))
                                      for c, d, n in commonest_confusions(sc["50ms"][table])))
    print("\nvelocity: rank correlation with the reference's, median over the files whose reference velocities vary (files)")
    for key, sc in results["scores"].items():
        print(f"{key:<18}" + "".join(f"{c:>5} {v['median']:.2f} ({v['files']})" if v["files"] else f"{c:>5} -" for c, v in sc["velocity"].items()))
    if acc_notes:
        print(f"\nnotes per minute of the accompaniment alone ({acc_notes['minutes']:.1f} min, no drum struck; run as the mixes are)")
        for tool in ("plugin", "transcribe"):
            n = acc_notes[tool]
            print(f"{tool:<18}{n['all']:>7.1f}  (" + "  ".join(f"{c} {n[c]:.1f}" for c in CLASSES) + ")")
    rt = stats["audio_s"] / stats["plugin_cpu_s"] if stats["plugin_cpu_s"] else 0
    rt_cli = stats["audio_s"] / stats["transcribe_cpu_s"] if stats["transcribe_cpu_s"] else 0
    print(f"\nplugin (lilv, 256-frame blocks): {rt:.0f}x real time on one core; latency {stats['latency_frames']} frames; "
          f"block budget {stats['worst_block_budget_us']:.0f} us")
    print(f"  block CPU time: 99.9th percentile {stats['p999_block_us']:.1f} us (worst file); worst block "
          f"{stats['worst_unpreempted_block_us']:.1f} us among blocks not preempted, {stats['worst_block_us']:.1f} us "
          f"over all ({stats['preempted_blocks']} of {stats['blocks']} blocks were preempted by other load)")
    if worst:
        print(f"  the worst block: block {worst[2]} of {os.path.relpath(worst[0], a.corpus)}; that file run again: worst block "
              f"{stats['worst_block_again_us']:.1f} us (block {stats['worst_block_again_index']})")
    print(f"inside run(): {stats['allocs']} allocations, {stats['frees']} frees, {stats['locks']} locks; "
          f"atom output well-formed: {stats['sequence_ok']}; "
          f"random 1..8192 blocks differ from 256 in {stats['random_block_mismatches']} of {stats['files']} files")
    print(f"vdrum-transcribe: {rt_cli:.0f}x real time (process CPU time, file decoding included)")
    print(f"results: {os.path.join(out, 'results.json')}")


if __name__ == "__main__":
    main()
