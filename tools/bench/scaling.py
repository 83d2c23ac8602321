#!/usr/bin/env python3
"""Scaling table: BVH build time, frame time at 1 MP and memory per particle
for growing particle counts of one scene recipe (rbfbench --scene, same seed),
in the shape of the paper's scaling table. With --qualities it also times the
three BVH build qualities against the frame time each gives (for trajectories,
where the build is paid every frame).

    tools/bench/scaling.py --rbfbench build/tools/rbfbench \
        --sizes 10k,100k,1M,4M --out scaling        # scaling.md, .csv, .png

Sizes above --all-qualities-up-to (default 10M: an 82M frame takes minutes on a
busy 2-core machine) are run with --big-qualities only (default medium).
With --time-v each rbfbench runs under /usr/bin/time -v and the row records
its wall time and maximum resident set size as time reports them.

Each size is one rbfbench process (--drop-staged, so bytes/particle is all the
scene keeps). Build and frame times are wall clock: on a shared machine
compare rows of one run and quote the load average the table records.
The plot needs matplotlib; without it only the table and CSV are written.
"""
import argparse
import csv
import json
import os
import subprocess
import sys


def parse_count(text):
    text = text.strip()
    mult = {"k": 1000, "K": 1000, "M": 1000000, "G": 1000000000}
    if text and text[-1] in mult:
        return int(float(text[:-1]) * mult[text[-1]])
    return int(text)


def run_one(args, n, quality):
    cmd = [args.rbfbench, "--scene", args.scene, "--n", str(n), "--seed", str(args.seed),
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
        return {"n": n, "quality": quality, "failed": proc.stderr.strip().splitlines()[-1:]}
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
        "n": n, "quality": quality, "backend": r["backend"], "threads": d["threads"],
        "build_ms": s["bvh_build_ms"], "frame_median_ms": r["median_ms"], "frame_min_ms": r["min_ms"],
        "particles_per_s": n / (s["bvh_build_ms"] * 1e-3),
        "bytes_per_particle": (s["bytes"] + s.get("staged_bytes", 0)) / n,
        "peak_rss_mb": d.get("peak_rss_kb", 0) / 1024.0,
        "load": d["cpu"]["load_average_start"], "cpu": d["cpu"]["model"],
        "command": " ".join(cmd),
    })


def fmt_row(r):
    if "failed" in r:
        return "| %d | %s | failed: %s | | | | | |" % (r["n"], r["quality"], " ".join(r["failed"]))
    return "| %d | %s | %.1f | %.2f M/s | %.1f (min %.1f) | %.2f | %.0f | %.1f |" % (
        r["n"], r["quality"], r["build_ms"], r["particles_per_s"] / 1e6, r["frame_median_ms"],
        r["frame_min_ms"], r["bytes_per_particle"], r["peak_rss_mb"], r["load"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rbfbench", default="build/tools/rbfbench")
    ap.add_argument("--scene", default="uniform", help="rbfbench --scene recipe")
    ap.add_argument("--seed", type=int, default=1)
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
    args = ap.parse_args()
    if not os.access(args.rbfbench, os.X_OK):
        sys.exit("scaling.py: %s is not an executable rbfbench (--rbfbench PATH)" % args.rbfbench)

    rows = []
    limit = parse_count(args.all_qualities_up_to)
    for n in [parse_count(x) for x in args.sizes.split(",")]:
        for q in (args.qualities if n <= limit else args.big_qualities).split(","):
            r = run_one(args, n, q)
            rows.append(r)
            print(fmt_row(r), file=sys.stderr, flush=True)

    ok = [r for r in rows if "failed" not in r]
    with open(args.out + ".md", "w") as f:
        if ok:
            f.write("CPU: %s, %d threads, backend %s, %dx%d, scene %s seed %d; load average "
                    "%.1f-%.1f over the runs\n\n" % (
                        ok[0]["cpu"], ok[0]["threads"], ok[0]["backend"], args.size, args.size,
                        args.scene, args.seed, min(r["load"] for r in ok),
                        max(r["load"] for r in ok)))
        f.write("| particles | BVH quality | build ms | build rate | frame ms (median) "
                "| bytes/particle (scene + staged) | peak RSS MB | load at start |\n")
        f.write("|---:|---|---:|---:|---:|---:|---:|---:|\n")
        for r in rows:
            f.write(fmt_row(r) + "\n")
    with open(args.out + ".csv", "w", newline="") as f:
        keys = ["n", "quality", "backend", "threads", "build_ms", "particles_per_s",
                "frame_median_ms", "frame_min_ms", "bytes_per_particle", "peak_rss_mb", "load",
                "time_v_max_rss_mb", "time_v_wall_s", "cpu", "command"]
        w = csv.DictWriter(f, fieldnames=keys + ["failed"], extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("scaling.py: matplotlib not installed, no plot", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for q in args.qualities.split(","):
        qs = [r for r in ok if r["quality"] == q]
        if not qs:
            continue
        ns = [r["n"] for r in qs]
        ax.loglog(ns, [r["frame_median_ms"] for r in qs], "o-", label="frame (%s BVH)" % q)
        ax.loglog(ns, [r["build_ms"] for r in qs], "s--", label="BVH build (%s)" % q)
    ax.set_xlabel("particles")
    ax.set_ylabel("ms")
    ax.set_title("rbfvol scaling, %s scene, %dx%d" % (args.scene, args.size, args.size))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
