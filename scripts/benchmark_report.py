#!/usr/bin/env python3
"""Turn the OMPL benchmark database (ompl_benchmark_statistics output of bench_ompl's logs) into
the paper's Fig. 6(b) (mean and 95 % confidence interval of tree nodes, planning time and path cost
per start heading difference, GMM against random sampling) and a markdown table of medians per
planner and world, plus the issue's targets evaluated on the same runs.

Usage: /usr/bin/python3 scripts/benchmark_report.py RESULTS.db --out DIR [--check]
Writes DIR/fig6b.png, DIR/fig6b.svg and DIR/ompl_table.md. --check exits non-zero unless the
database has runs of every planner group and all outputs were written (the CI pipeline test).
Needs Debian's python3-matplotlib (the pyenv python3 on PATH has none).
"""
import argparse
import math
import os
import sqlite3
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GMM = "CurveBiRRT_gmm"
RANDOM = "CurveBiRRT_random"
PLANNER_ORDER = [GMM, RANDOM, "RRTConnect_ReedsShepp", "RRTConnect_Dubins", "RRTstar_Dubins", "BITstar_Dubins"]

# Two-sided 95 % Student t quantiles for small samples (df 1..30); 1.96 beyond.
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
       2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
       2.045, 2.042]


def t95(n):
    df = n - 1
    return T95[df - 1] if 1 <= df <= len(T95) else 1.96


def mean_ci(values):
    """Mean and half-width of its 95 % confidence interval (0 for fewer than two values)."""
    if not values:
        return float("nan"), 0.0
    m = statistics.fmean(values)
    if len(values) < 2:
        return m, 0.0
    return m, t95(len(values)) * statistics.stdev(values) / math.sqrt(len(values))


def median(values):
    return statistics.median(values) if values else None


def load_runs(db):
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    cols = {r[1] for r in con.execute("PRAGMA table_info(experiments)")}
    heading = "e.heading_difference_deg" if "heading_difference_deg" in cols else "NULL"
    rows = con.execute(
        f"""SELECT e.name AS world, {heading} AS heading, p.name AS planner, r.*
            FROM runs r JOIN experiments e ON r.experimentid = e.id
            JOIN plannerConfigs p ON r.plannerid = p.id""").fetchall()
    con.close()
    runs = []
    for r in rows:
        d = dict(r)
        d["planner"] = d["planner"].replace("geometric_", "")
        # "solved" counts approximate solutions too: only exact ones carry our path columns.
        d["exact"] = bool(d.get("solved")) and not d.get("approximate_solution") and d.get("path_length") is not None
        runs.append(d)
    return runs


def plot_fig6b(runs, out_dir):
    disk = [r for r in runs if r["world"] == "disk_world" and r["heading"] is not None]
    headings = sorted({r["heading"] for r in disk}, reverse=True)
    panels = [("tree_nodes", "tree nodes"), ("time", "planning time (s)"), ("path_length", "path cost (m)")]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, (col, label) in zip(axes, panels):
        for planner, colour, offset in ((GMM, "tab:blue", -1.0), (RANDOM, "tab:orange", 1.0)):
            xs, ms, cis = [], [], []
            for h in headings:
                vals = [r[col] for r in disk if r["planner"] == planner and r["heading"] == h and r["exact"]]
                if vals:
                    m, ci = mean_ci(vals)
                    xs.append(h + offset)
                    ms.append(m)
                    cis.append(ci)
            ax.errorbar(xs, ms, yerr=cis, fmt="o-", capsize=3, color=colour,
                        label="GMM" if planner == GMM else "random")
        ax.set_xlabel("start heading difference (deg)")
        ax.set_ylabel(label)
        ax.set_xticks(headings)
        ax.invert_xaxis()
        ax.grid(alpha=0.3)
    axes[0].legend()
    fig.suptitle("CurveBiRRT on the paper's 15-disk worlds: mean and 95 % CI over solved runs")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out_dir, "fig6b." + ext), dpi=110)
    plt.close(fig)


def fmt(v, digits=3):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}g}" if abs(v) < 1000 else f"{v:.0f}"
    return str(v)


def world_groups(runs):
    """(label, runs): extra worlds as they are; disk worlds all headings, and restricted to the worlds
    (heading, seed) that RRT*/BIT* also ran on, so every planner is compared on the same worlds."""
    ref_worlds = {(r["heading"], r["world_seed"]) for r in runs
                  if r["world"] == "disk_world" and r["planner"] in ("RRTstar_Dubins", "BITstar_Dubins")}
    disk = [r for r in runs if r["world"] == "disk_world"]
    groups = [("disk_world (all headings)", disk),
              ("disk_world (RRT*/BIT* worlds)", [r for r in disk if (r["heading"], r["world_seed"]) in ref_worlds])]
    for w in sorted({r["world"] for r in runs} - {"disk_world"}):
        groups.append((w, [r for r in runs if r["world"] == w]))
    return groups


def planner_stats(rs):
    ex = [r for r in rs if r["exact"]]
    return {
        "runs": len(rs),
        "success": 100.0 * len(ex) / len(rs) if rs else 0.0,
        "first": median([r["time_to_first_solution"] for r in ex]),
        "time": median([r["time"] for r in rs]),
        "nodes": median([r["tree_nodes"] for r in ex]),
        "length": median([r["path_length"] for r in ex]),
        "kmax": median([r["max_curvature"] for r in ex]),
        "jump": median([r["max_curvature_jump"] for r in ex]),
        "clear": median([r["min_clearance"] for r in ex]),
        "cusps": median([r["cusps"] for r in ex]),
    }


def table(runs):
    lines = ["| world | planner | runs | solved % | median time to 1st solution (s) | median run time (s) | "
             "median nodes | median length (m) | median max abs(kappa) (1/m) | median max kappa jump (1/m) | "
             "median min clearance (m) | median cusps |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, rs in world_groups(runs):
        for planner in PLANNER_ORDER:
            prs = [r for r in rs if r["planner"] == planner]
            if not prs:
                continue
            s = planner_stats(prs)
            lines.append(f"| {label} | {planner} | {s['runs']} | {s['success']:.0f} | {fmt(s['first'])} | "
                         f"{fmt(s['time'])} | {fmt(s['nodes'])} | {fmt(s['length'])} | {fmt(s['kmax'])} | "
                         f"{fmt(s['jump'])} | {fmt(s['clear'])} | {fmt(s['cusps'])} |")
    return "\n".join(lines)


def fig6b_table(runs):
    disk = [r for r in runs if r["world"] == "disk_world" and r["heading"] is not None]
    headings = sorted({r["heading"] for r in disk}, reverse=True)
    lines = ["| heading diff (deg) | solved GMM / random | nodes GMM | nodes random | time GMM (s) | time random (s) | "
             "cost GMM (m) | cost random (m) | fewer nodes | shorter |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    verdicts = []
    for h in headings:
        cells = {}
        for p in (GMM, RANDOM):
            rs = [r for r in disk if r["planner"] == p and r["heading"] == h]
            ex = [r for r in rs if r["exact"]]
            cells[p] = (len(ex), len(rs), {c: mean_ci([r[c] for r in ex]) for c in ("tree_nodes", "time", "path_length")})
        g, r_ = cells[GMM][2], cells[RANDOM][2]
        fewer = g["tree_nodes"][0] < r_["tree_nodes"][0]
        shorter = g["path_length"][0] < r_["path_length"][0]
        verdicts.append((fewer, shorter))

        def mc(v):
            return "-" if math.isnan(v[0]) else f"{v[0]:.3g} +- {v[1]:.2g}"
        lines.append(f"| {h} | {cells[GMM][0]}/{cells[GMM][1]} / {cells[RANDOM][0]}/{cells[RANDOM][1]} | "
                     f"{mc(g['tree_nodes'])} | {mc(r_['tree_nodes'])} | {mc(g['time'])} | {mc(r_['time'])} | "
                     f"{mc(g['path_length'])} | {mc(r_['path_length'])} | {'yes' if fewer else 'no'} | "
                     f"{'yes' if shorter else 'no'} |")
    return "\n".join(lines), verdicts


def targets(runs, verdicts):
    out = []
    fewer = sum(v[0] for v in verdicts)
    shorter = sum(v[1] for v in verdicts)
    n = len(verdicts)
    ok = n > 0 and fewer == n and shorter == n
    out.append(f"- GMM fewer nodes than random at {fewer}/{n} heading differences, shorter mean path at "
               f"{shorter}/{n}: **{'met' if ok else 'not met'}**")
    for label, rs in world_groups(runs):
        if label == "disk_world (RRT*/BIT* worlds)":
            continue
        g = planner_stats([r for r in rs if r["planner"] == GMM])
        rsc = planner_stats([r for r in rs if r["planner"] == "RRTConnect_ReedsShepp"])
        if g["first"] is not None and rsc["first"] is not None:
            met = g["first"] <= rsc["first"]
            out.append(f"- {label}: median time to first solution CurveBiRRT_gmm {fmt(g['first'])} s vs "
                       f"RRTConnect_ReedsShepp {fmt(rsc['first'])} s: **{'met' if met else 'not met'}**")
    for label, rs in world_groups(runs):
        if label == "disk_world (all headings)":
            continue
        g = planner_stats([r for r in rs if r["planner"] == GMM])
        star = planner_stats([r for r in rs if r["planner"] == "RRTstar_Dubins"])
        if g["length"] is None or star["length"] is None:
            out.append(f"- {label}: length vs RRT*: no comparison (CurveBiRRT_gmm solved {g['success']:.0f} %, "
                       f"RRTstar_Dubins solved {star['success']:.0f} %)")
            continue
        ratio = g["length"] / star["length"]
        out.append(f"- {label}: median length CurveBiRRT_gmm {fmt(g['length'])} m vs RRTstar_Dubins "
                   f"{fmt(star['length'])} m (ratio {ratio:.3f}, RRT* solved {star['success']:.0f} %), max kappa "
                   f"jump {fmt(g['jump'])} vs {fmt(star['jump'])} 1/m: **{'met' if ratio <= 1.15 else 'not met'}**")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("db")
    ap.add_argument("--out", required=True)
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    if not os.path.isfile(args.db):
        sys.exit(f"benchmark_report: no database '{args.db}'")
    os.makedirs(args.out, exist_ok=True)
    runs = load_runs(args.db)
    if not runs:
        sys.exit(f"benchmark_report: database '{args.db}' has no runs")
    plot_fig6b(runs, args.out)
    fig_md, verdicts = fig6b_table(runs)
    md = ("## Fig. 6(b): GMM vs random (mean +- 95 % CI over solved runs)\n\n" + fig_md +
          "\n\n## Medians per planner and world\n\n" + table(runs) +
          "\n\n## Targets\n\n" + targets(runs, verdicts) + "\n")
    with open(os.path.join(args.out, "ompl_table.md"), "w") as f:
        f.write(md)
    print(md)
    if args.check:
        missing = [p for p in PLANNER_ORDER if not any(r["planner"] == p for r in runs)]
        files = [os.path.join(args.out, n) for n in ("fig6b.png", "fig6b.svg", "ompl_table.md")]
        bad = [f for f in files if not os.path.isfile(f) or os.path.getsize(f) == 0]
        if missing or bad:
            sys.exit(f"benchmark_report --check: planners without runs {missing}, missing outputs {bad}")
        print(f"benchmark_report --check: {len(runs)} runs, all planners present, outputs written")


if __name__ == "__main__":
    main()
