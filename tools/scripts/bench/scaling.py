#!/usr/bin/env python3
"""Scaling table: BVH build time, frame time at 1 MP and memory per particle
for growing particle counts, in the shape of the paper's scaling table: nested
subsets of one data set (--subsets-of or --file), or one scene recipe per size
(--scene). With --qualities it also times the three BVH build qualities against
the frame time each gives (for trajectories, where the build is paid every frame).

    tools/scripts/bench/scaling.py --rbfbench build/tools/rbfbench \\
        --subsets-of "--scene clustered --n 82M" \\
        --sizes 10k,100k,1M,10M,82M --out scaling   # scaling.md, .csv, .png
    tools/scripts/bench/scaling.py --file snapshot.rbfp --sizes 10k,100k,1M --out scaling
    tools/scripts/bench/scaling.py --scene uniform --sizes 10k,100k,1M,4M --out scaling

Subsets (--subsets-of ARGS, or --file PATH for --subsets-of "--file PATH"):
every size runs rbfbench ARGS --subset N --seed S, so each row is N particles
of the same data set, the subsets nested (the 10K row's particles are among
the 100K row's, and so on), with the full set's radii, camera, transfer function
and dt. The full data set is generated or read again in every row, so its
generation or read time is in each row's wall time (not in build or frame
time), and the peak RSS of a small row is mostly the full set's arrays.

Recipes (--scene NAME, the default mode): every size is a new scene of that
recipe, rbfbench --scene NAME --n N --seed S; the built-in recipes shrink the
radius as N^(-1/3), so each row is a different data set.

Sizes run in the order given (give the largest first to be sure of the
longest row in a limited time) and are tabled in increasing order.
Sizes above --all-qualities-up-to (default 10M: an 82M frame takes minutes on a
busy 2-core machine) are run with --big-qualities only (default medium).
With --time-v each rbfbench runs under /usr/bin/time -v and the row records
its wall time and maximum resident set size as time reports them.

Each size is one rbfbench process (--drop-staged, so bytes/particle is all the
scene keeps). Build and frame times are wall clock: on a shared machine
compare rows of one run and quote the load averages the table records (at
the start and the end of each row's rbfbench).
The plot needs matplotlib; without it only the table and CSV are written.

--from-csv A.csv[,B.csv...] runs nothing: it reads the rows of earlier runs
(their CSVs) and writes the table of all of them (a run column when there are
several) and a plot of the lowest frame and build time each size and quality
had over the runs (on a shared machine the lowest is the least disturbed).
"""
import argparse
import csv
import json
import os
import shlex
import subprocess
import sys


def parse_count(text):
    text = text.strip()
    mult = {"k": 1000, "K": 1000, "M": 1000000, "G": 1000000000}
    if text and text[-1] in mult:
        return int(round(float(text[:-1]) * mult[text[-1]]))
    return int(text)


def data_args(args, n):
    """The rbfbench options that give the row's particles."""
    if args.subsets_of is not None:
        return shlex.split(args.subsets_of) + ["--subset", str(n), "--seed", str(args.seed)]
    return ["--scene", args.scene, "--n", str(n), "--seed", str(args.seed)]


def run_one(args, n, quality):
    cmd = [args.rbfbench] + data_args(args, n) + [
        "--bvh-quality", quality, "--frames", str(args.frames), "--no-error",
        "--kernel-seconds", "0.01", "--drop-staged", "--json", "-", "--quiet",
        "--no-progress", "--width", str(args.size), "--height", str(args.size)]
    if args.backend:
        cmd += ["--backends", args.backend]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    run = ["/usr/bin/time", "-v"] + cmd if args.time_v else cmd
    proc = subprocess.run(run, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        lines = [l for l in proc.stderr.strip().splitlines() if l.startswith("rbfbench")]
        return {"n": n, "quality": quality, "failed": lines[-1:] or ["exit %d" % proc.returncode],
                "command": " ".join(cmd)}
    d = json.loads(proc.stdout)
    s, r = d["scene"], d["results"][0]
    timed = {}
    for line in proc.stderr.splitlines() if args.time_v else []:
        key, _, value = line.strip().partition(": ")
        if key == "Maximum resident set size (kbytes)":
            timed["time_v_max_rss_mb"] = int(value) / 1024.0
        elif key.startswith("Elapsed (wall clock) time"):
            secs = 0.0
            for part in value.split(":"):
                secs = secs * 60 + float(part)
            timed["time_v_wall_s"] = secs
    return dict(timed, **{
        "n": s["n"], "quality": quality, "backend": r["backend"], "threads": d["threads"],
        "subset_of": s.get("subset_of", ""),
        "build_ms": s["bvh_build_ms"], "frame_median_ms": r["median_ms"], "frame_min_ms": r["min_ms"],
        "particles_per_s": s["n"] / (s["bvh_build_ms"] * 1e-3),
        "bytes_per_particle": (s["bytes"] + s.get("staged_bytes", 0)) / s["n"],
        "peak_rss_mb": d.get("peak_rss_kb", 0) / 1024.0,
        "load": d["cpu"]["load_average_start"], "load_end": d["cpu"]["load_average_end"],
        "cpu": d["cpu"]["model"], "command": " ".join(cmd),
    })


NUMERIC = ["build_ms", "particles_per_s", "frame_median_ms", "frame_min_ms",
           "bytes_per_particle", "peak_rss_mb", "load", "load_end", "time_v_max_rss_mb",
           "time_v_wall_s"]


def read_csv_rows(paths):
    """Rows of earlier runs' CSVs, numbers as numbers, each tagged with its run (1, 2, ...)."""
    rows = []
    for k, path in enumerate(paths):
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                r = {key: v for key, v in r.items() if v not in ("", None)}
                r["n"], r["threads"] = int(r["n"]), int(r.get("threads", 0))
                for key in NUMERIC:
                    if key in r:
                        r[key] = float(r[key])
                if "failed" in r:
                    r["failed"] = [r["failed"]]
                r["run"] = k + 1
                rows.append(r)
    return rows


def fmt_row(r, runs=False):
    lead = "| %d | %s | " % (r["n"], r["quality"]) + ("%d | " % r["run"] if runs else "")
    if "failed" in r:
        return lead + "failed: %s | | | | | | |" % " ".join(r["failed"])
    wall = "%.1f" % r["time_v_wall_s"] if "time_v_wall_s" in r else ""
    return lead + "%.1f | %.2f M/s | %.1f (min %.1f) | %.2f | %.0f | %s | %.1f-%.1f |" % (
        r["build_ms"], r["particles_per_s"] / 1e6, r["frame_median_ms"],
        r["frame_min_ms"], r["bytes_per_particle"], r.get("time_v_max_rss_mb", r["peak_rss_mb"]),
        wall, r["load"], r["load_end"])


def describe(args):
    if args.subsets_of is not None:
        return "%dx%d, nested subsets (seed %d) of one data set: rbfbench %s" % (
            args.size, args.size, args.seed, args.subsets_of)
    return "%dx%d, one %s scene per size (seed %d)" % (args.size, args.size, args.scene, args.seed)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rbfbench", default="build/tools/rbfbench")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--scene", help="rbfbench --scene recipe, one scene per size "
                      "(default uniform)")
    mode.add_argument("--subsets-of", metavar="ARGS",
                      help='rbfbench options of the full data set, e.g. "--scene clustered '
                      '--n 82M" or "--file DATA --radius-mode ..."; each size is --subset N of it')
    mode.add_argument("--file", help='short for --subsets-of "--file FILE"')
    ap.add_argument("--seed", type=int, default=1,
                    help="rbfbench --seed (recipes: the scene; subsets: the subset, and the "
                    "scene if ARGS generates one)")
    ap.add_argument("--sizes", default="10k,100k,1M,4M",
                    help="comma list of particle counts (k/M suffixes)")
    ap.add_argument("--qualities", default="medium",
                    help="comma list of low,medium,high (each size is run with each)")
    ap.add_argument("--frames", type=int, default=3, help="timed frames per size")
    ap.add_argument("--size", type=int, default=1024, help="image side (1024: 1 MP)")
    ap.add_argument("--backend", default="", help="rbfbench --backends (default: all it runs)")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--all-qualities-up-to", default="10M",
                    help="larger sizes run only --big-qualities")
    ap.add_argument("--big-qualities", default="medium")
    ap.add_argument("--time-v", action="store_true",
                    help="run each rbfbench under /usr/bin/time -v (peak RSS, wall time)")
    ap.add_argument("--out", default="scaling", help="output prefix (.md, .csv, .png)")
    ap.add_argument("--from-csv", metavar="LIST",
                    help="comma list of earlier runs' CSVs: table and plot of those, no runs")
    args = ap.parse_args()
    if args.file is not None:
        args.subsets_of = "--file " + shlex.quote(args.file)
    if args.scene is None:
        args.scene = "uniform"
    if args.from_csv:
        rows = read_csv_rows(args.from_csv.split(","))
        first = [r["command"] for r in rows if "failed" not in r and "command" in r][:1]
        return write_outputs(args, rows, "rows of %s (first: %s)" % (
            args.from_csv, first[0] if first else "no run succeeded"),
            plot_title(first[0].split() if first else []))
    if not os.access(args.rbfbench, os.X_OK):
        sys.exit("scaling.py: %s is not an executable rbfbench (--rbfbench PATH)" % args.rbfbench)
    try:
        sizes = [parse_count(x) for x in args.sizes.split(",")]
        limit = parse_count(args.all_qualities_up_to)
    except ValueError as e:
        sys.exit("scaling.py: --sizes / --all-qualities-up-to: %s" % e)
    if args.subsets_of is not None and "--subset" in shlex.split(args.subsets_of):
        sys.exit("scaling.py: --subsets-of gives the full data set: leave --subset out of it")

    rows = []
    for n in sizes:
        for q in (args.qualities if n <= limit else args.big_qualities).split(","):
            r = run_one(args, n, q)
            rows.append(r)
            print(fmt_row(r), file=sys.stderr, flush=True)
    write_outputs(args, rows, describe(args), plot_title(shlex.split(rows[0]["command"])))


def plot_title(cmd):
    """What the rows are, short enough for a plot: the data set's options of one
    row's rbfbench command (up to --bvh-quality), without the row's --subset N / --n N."""
    if not cmd:
        return "rbfvol scaling"
    end = cmd.index("--bvh-quality") if "--bvh-quality" in cmd else len(cmd)
    data = cmd[1:end]
    subsets = "--subset" in data
    for opt in ("--subset",) if subsets else ("--n",):
        if opt in data:
            k = data.index(opt)
            del data[k:k + 2]
    size = cmd[cmd.index("--width") + 1] if "--width" in cmd else "?"
    return "rbfvol scaling, %s %s, %s px wide" % (
        "subsets of" if subsets else "one scene per size:", " ".join(data), size)


def write_outputs(args, rows, what, title):
    # Rows by size, then quality, whatever order they ran in (e.g. the largest first).
    order = {q: i for i, q in enumerate(["low", "medium", "high"])}
    rows.sort(key=lambda r: (r["n"], order.get(r["quality"], 3), r.get("run", 0)))
    ok = [r for r in rows if "failed" not in r]
    runs = len({r.get("run", 0) for r in rows}) > 1
    with open(args.out + ".md", "w") as f:
        if ok:
            f.write("CPU: %s, %d threads, backend %s, %s; load average %.1f-%.1f over "
                    "the runs\n\n" % (
                        ok[0]["cpu"], ok[0]["threads"], ok[0]["backend"], what,
                        min(min(r["load"], r["load_end"]) for r in ok),
                        max(max(r["load"], r["load_end"]) for r in ok)))
        f.write("| particles | BVH quality | " + ("run | " if runs else "") +
                "build ms | build rate | frame ms (median) "
                "| bytes/particle (scene + staged) | peak RSS MB | wall s | load start-end |\n")
        f.write("|---:|---|" + ("---:|" if runs else "") + "---:|---:|---:|---:|---:|---:|---:|\n")
        for r in rows:
            f.write(fmt_row(r, runs) + "\n")
    with open(args.out + ".csv", "w", newline="") as f:
        keys = ["n", "subset_of", "quality", "run", "backend", "threads", "build_ms", "particles_per_s",
                "frame_median_ms", "frame_min_ms", "bytes_per_particle", "peak_rss_mb", "load",
                "load_end", "time_v_max_rss_mb", "time_v_wall_s", "cpu", "command"]
        w = csv.DictWriter(f, fieldnames=keys + ["failed"], extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(dict(r, failed=" ".join(r["failed"])) if "failed" in r else r)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("scaling.py: matplotlib not installed, no plot", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, q in enumerate(["low", "medium", "high"]):
        ns = sorted({r["n"] for r in ok if r["quality"] == q})
        if not ns:
            continue
        low = {key: [min(r[key] for r in ok if r["quality"] == q and r["n"] == n) for n in ns]
               for key in ("frame_median_ms", "build_ms")}  # over the runs, if several
        colour = "C%d" % k  # one colour per quality: frame solid, build dashed
        ax.loglog(ns, low["frame_median_ms"], "o-", color=colour, label="frame (%s BVH)" % q)
        ax.loglog(ns, low["build_ms"], "s--", color=colour, label="BVH build (%s)" % q)
    ax.set_xlabel("particles")
    ax.set_ylabel("ms")
    ax.set_title(title + (" (lowest of %d runs)" % len({r.get("run", 0) for r in ok})
                          if runs else ""), fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
