#!/usr/bin/env python3
"""Best cost over time from OMPL Benchmark logs (bench_cost_over_time) as one figure.

    scripts/plot_cost_over_time.py LOG_OR_DIR... [--out docs/cost_over_time.png] [--tmin 0.01] [--tmax 1]

Per world (the log's experiment name) one panel; per planner the median over its runs of the best
path length found by time t (a run that has none yet counts as infinite, so the line starts once
half the runs are solved). A run's curve is its best-cost progress property (CurveBiRRT's "best
cost", OMPL's planners' own) and its final answer at the run's time; a simplified answer (RRTConnect)
counts from time + simplification time. Needs python3-matplotlib (Debian). Exit status: 0 done,
1 a log could not be read, 2 a usage error.
"""
import argparse
import glob
import math
import os
import sys


class LogError(Exception):
    pass


def parse_log(path):
    """(experiment, {planner: [run points]}) of one OMPL Benchmark log; a run is a list of (t, cost)."""
    with open(path, encoding="utf-8") as f:
        lines = [line.rstrip("\n") for line in f]
    experiment = next((l[len("Experiment "):] for l in lines if l.startswith("Experiment ")), None)
    if experiment is None:
        raise LogError(f"{path}: no 'Experiment' line: not an OMPL Benchmark log")
    try:
        i = max(k for k, l in enumerate(lines) if l.startswith("|>>>"))
        while not lines[i].endswith(" planners"):
            i += 1
    except (ValueError, IndexError):
        raise LogError(f"{path}: no planner section")
    planners = {}
    count = int(lines[i].split()[0])
    i += 1
    for _ in range(count):
        name = lines[i].removeprefix("geometric_")
        i += 1
        i += int(lines[i].split()[0]) + 1  # common properties
        nprops = int(lines[i].split()[0])
        props = [" ".join(l.split()[:-1]) for l in lines[i + 1:i + 1 + nprops]]
        i += nprops + 1
        nruns = int(lines[i].split()[0])
        runs = []
        for l in lines[i + 1:i + 1 + nruns]:
            values = [v.strip() for v in l.split(";")]
            runs.append(dict(zip(props, values)))
        i += nruns + 1
        progress = [[] for _ in runs]
        if lines[i].endswith("progress properties for each run"):
            nprog = int(lines[i].split()[0])
            names = [" ".join(l.split()[:-1]) for l in lines[i + 1:i + 1 + nprog]]
            i += nprog + 1
            nprogruns = int(lines[i].split()[0])
            cost_col = next((k for k, n in enumerate(names) if n.startswith("best cost")), None)
            time_col = names.index("time") if "time" in names else None
            for r, l in enumerate(lines[i + 1:i + 1 + nprogruns]):
                for rec in filter(None, l.split(";")):
                    fields = rec.split(",")
                    if cost_col is not None and time_col is not None and r < len(progress):
                        progress[r].append((float(fields[time_col]), number(fields[cost_col])))
            i += nprogruns + 1
        if lines[i] != ".":
            raise LogError(f"{path}: planner {name}: expected '.' at line {i + 1}")
        i += 1
        points = planners.setdefault(name, [])
        for run, prog in zip(runs, progress):
            points.append(prog + final_points(run))
    return experiment, planners


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.inf


def final_points(run):
    """The run's own answer: its best cost (or solution length) at its time, a simplified one later."""
    if run.get("solved") != "1" or run.get("approximate solution") == "1":
        return []
    t = number(run.get("time", "inf"))
    cost = number(run.get("best cost", run.get("solution length", "inf")))
    points = [(t, cost)]
    if "simplified solution length" in run:
        points.append((t + number(run.get("simplification time", "0")), number(run["simplified solution length"])))
    return points


def best_by(points, t):
    return min((c for (pt, c) in points if pt <= t), default=math.inf)


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("logs", nargs="+", help="OMPL Benchmark .log files or folders of them")
    ap.add_argument("--out", default="docs/cost_over_time.png")
    ap.add_argument("--tmin", type=float, default=0.01)
    ap.add_argument("--tmax", type=float, default=1.0)
    args = ap.parse_args()
    if not (0 < args.tmin < args.tmax):
        ap.error("--tmin and --tmax need 0 < tmin < tmax")
    files = []
    for item in args.logs:
        files += sorted(glob.glob(os.path.join(item, "*.log"))) if os.path.isdir(item) else [item]
    if not files:
        print("plot_cost_over_time: no .log files", file=sys.stderr)
        return 1
    worlds = {}
    try:
        for f in files:
            experiment, planners = parse_log(f)
            for name, runs in planners.items():
                worlds.setdefault(experiment, {}).setdefault(name, []).extend(runs)
    except (OSError, LogError, ValueError, IndexError) as e:
        print(f"plot_cost_over_time: {e}", file=sys.stderr)
        return 1

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = [args.tmin * (args.tmax / args.tmin) ** (k / 80) for k in range(81)]
    names = sorted({n for w in worlds.values() for n in w})
    colours = {n: plt.cm.tab10(k % 10) for k, n in enumerate(names)}
    cols = min(3, len(worlds))
    rows = math.ceil(len(worlds) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.8 * rows), squeeze=False)
    for ax, (world, planners) in zip(axes.flat, sorted(worlds.items())):
        for name in names:
            runs = planners.get(name)
            if not runs:
                continue
            med = [median([best_by(r, t) for r in runs]) for t in grid]
            ys = [m if math.isfinite(m) else float("nan") for m in med]
            ax.plot(grid, ys, color=colours[name], label=f"{name} ({len(runs)} runs)", drawstyle="steps-post")
        ax.set_xscale("log")
        ax.set_xlim(args.tmin, args.tmax)
        ax.set_title(world)
        ax.set_xlabel("time, s")
        ax.set_ylabel("best path length, m (median)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(worlds):]:
        ax.axis("off")
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"plot_cost_over_time: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
