#!/usr/bin/env python3
"""Pool the runs.csv files of several bench_closed_loop calls (a campaign run in chunks) into one
Markdown table: per set and scenario (layout), and all rows together.

    scripts/pool_runs.py OUT1/runs.csv OUT2/runs.csv ... [--label NAME]

Counts are summed; the standing shares are pooled (sums of CPU and budget over the sum of time
stood); the cycle time column is the median and the largest of the runs' p99s.
"""
import argparse
import csv
import statistics
import sys


def flag(row, key):
    return row[key] in ("1", "true")


def summary(rows):
    stood = sum(float(r["standing_s"]) for r in rows)
    share = lambda key: "%.2f" % (sum(float(r[key]) for r in rows) / stood) if stood > 0 else "-"
    p99 = [float(r["cycle_ms_p99"]) for r in rows if r["cycle_ms_p99"]]
    return [
        str(len(rows)),
        "%d (%.1f %%)" % (sum(flag(r, "reached_goal") for r in rows), 100.0 * sum(flag(r, "reached_goal") for r in rows) / len(rows)),
        str(sum(flag(r, "collided") and flag(r, "collided_while_moving") for r in rows)),
        str(sum(flag(r, "collided") and not flag(r, "collided_while_moving") for r in rows)),
        str(sum(flag(r, "frozen") for r in rows)),
        "%.1f / %.1f" % (statistics.median(p99), max(p99)) if p99 else "-",
        "%.0f" % stood,
        share("standing_cpu_s"),
        share("standing_budget_s"),
    ]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="runs.csv files")
    parser.add_argument("--label", default="all", help="name of the pooled row")
    args = parser.parse_args()
    rows = []
    for path in args.runs:
        try:
            with open(path, newline="") as f:
                rows.extend(csv.DictReader(f))
        except OSError as e:
            sys.exit("pool_runs: %s: %s" % (path, e.strerror))
    if not rows:
        sys.exit("pool_runs: no runs in the given files")
    header = ["set", "scenario", "runs", "reached", "collided while moving", "collided standing", "frozen",
              "cycle ms p99, median / max", "time stood (s)", "CPU while standing", "planning budget while standing"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    groups = {}
    for r in rows:
        groups.setdefault((r["set"], r["scenario"]), []).append(r)
    for (set_name, scenario), group in sorted(groups.items()):
        print("| " + " | ".join([set_name, scenario] + summary(group)) + " |")
    print("| " + " | ".join(["", args.label] + summary(rows)) + " |")


if __name__ == "__main__":
    main()
