#!/usr/bin/env python3
"""Plots rbfbench results as error against ms per frame.

Each rbfbench JSON file (rbfbench ... --json FILE) gives one series per
knob: the values of its sweep (or its single run), plus one series for the
grid baseline (--baseline grid) if present. Every point is a setting a user
can choose; the Pareto front (no other point is both faster and more accurate)
is drawn as a line and marked, so the settings worth choosing stand out.

    tools/scripts/plot_tradeoff.py dt.json sigma.json grid.json -o tradeoff.png
    tools/scripts/plot_tradeoff.py *.json --metric max_abs --print-front

The error is the 'converged' one when the run had a converged reference
(--sweep dt/sigma/alpha-ext or --converged), else the error against the
reference at the same parameters. Needs matplotlib (tools/scripts/setup.sh installs it)
unless only --print-front is asked for.
"""
import argparse
import json
import os
import sys


def error_of(entry, metric):
    """The entry's converged error if it has one, else its same-parameter error."""
    for key in ("error_converged", "error"):
        e = entry.get(key)
        if e and e.get(metric) is not None:
            return e[metric]
    return None


def label_value(sweep, entry):
    v = entry.get("value")
    if v is None:
        return entry.get("backend", "")
    return str(v) if isinstance(v, str) else "%.3g" % v


def load_series(path, metric):
    """[(name, [(ms, error, label)])] from one rbfbench JSON file."""
    with open(path) as f:
        d = json.load(f)
    sweep = d.get("sweep")
    p = d.get("params", {})
    base = os.path.splitext(os.path.basename(path))[0]
    series = []
    pts = []
    for r in d.get("results", []):
        err = error_of(r, metric)
        if err is None or r.get("median_ms") is None:
            continue
        pts.append((r["median_ms"], err, label_value(sweep, r)))
    if pts:
        what = sweep if sweep else "run"
        name = "%s: %s (%s, sigma %g)" % (base, what, r.get("kernel", p.get("kernel", "gaussian")),
                                          p.get("sigma", 0))
        if sweep == "sigma":
            name = "%s: sigma (%s)" % (base, p.get("kernel", "gaussian"))
        elif sweep == "kernel":
            name = "%s: kernel (sigma %g)" % (base, p.get("sigma", 0))
        series.append((name, pts))
    grid = [(g["median_ms"], error_of(g, metric), "h=%.3g" % g["spacing"])
            for g in d.get("grid_baseline", []) if error_of(g, metric) is not None]
    if grid:
        series.append(("%s: grid baseline" % base, grid))
    return d, series


def pareto_front(points):
    """Points not dominated by another: sorted by time, each strictly more
    accurate than every faster one."""
    front, best = [], float("inf")
    for ms, err, label in sorted(points, key=lambda p: (p[0], p[1])):
        if err < best:
            front.append((ms, err, label))
            best = err
    return front


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("json", nargs="+", help="rbfbench --json output files")
    ap.add_argument("-o", "--output", default="tradeoff.png", help="PNG to write")
    ap.add_argument("--metric", choices=("rmse", "max_abs"), default="rmse")
    ap.add_argument("--title", default=None)
    ap.add_argument("--print-front", action="store_true",
                    help="print the Pareto front (ms, error, series, value) and write no plot "
                         "unless -o is given explicitly")
    args = ap.parse_args(argv)

    all_series, first = [], None
    for path in args.json:
        d, s = load_series(path, args.metric)
        first = first or d
        all_series += s
    if not all_series:
        sys.exit("plot_tradeoff: no results with an error in %s" % ", ".join(args.json))
    tagged = [(ms, err, (name, lab)) for name, pts in all_series for ms, err, lab in pts]
    front = pareto_front(tagged)
    if args.print_front:
        for ms, err, (name, lab) in front:
            print("%.6g\t%.6g\t%s\t%s" % (ms, err, name, lab))
        if "-o" not in argv and "--output" not in argv:
            return 0

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_tradeoff: matplotlib is missing (tools/scripts/setup.sh installs it)")
    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=120)
    markers = "osD^v<>ph*"
    for k, (name, pts) in enumerate(all_series):
        pts = sorted(pts)
        grid = name.endswith("grid baseline")
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="s" if grid else markers[k % 10],
                linestyle="--" if grid else "-", label=name, alpha=0.85)
        for ms, err, lab in pts:
            ax.annotate(lab, (ms, err), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.plot([p[0] for p in front], [p[1] for p in front], color="black", linewidth=2.5,
            alpha=0.25, zorder=0, label="Pareto front")
    ax.scatter([p[0] for p in front], [p[1] for p in front], s=120, facecolors="none",
               edgecolors="black", zorder=5)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("ms per frame (median)")
    ax.set_ylabel("%s error vs converged reference (premultiplied RGBA)" %
                  ("RMSE" if args.metric == "rmse" else "max abs"))
    sc = first.get("scene", {})
    pr = first.get("params", {})
    ax.set_title(args.title or "%s, N = %s, %dx%d, %s threads" % (
        sc.get("name", "?"), sc.get("n", "?"), pr.get("width", 0), pr.get("height", 0),
        first.get("threads", "?")), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(args.output)
    print("wrote %s (%d series, %d points on the Pareto front)" %
          (args.output, len(all_series), len(front)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
