#!/usr/bin/env bash
# The OMPL benchmark pipeline: bench_ompl logs -> ompl_benchmark_statistics SQLite -> Fig. 6(b) + table.
# Usage: scripts/benchmark_ompl.sh [--bench PATH/bench_ompl] [--out DIR] [--quick] [--check] [-- bench args...]
#   default bench: build/benchmarks/ompl/bench_ompl; default out: ompl_benchmark_results
#   --check: fail unless the database has rows of every planner and the figure/table exist (CI).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bench="$here/../build/benchmarks/ompl/bench_ompl"
out="ompl_benchmark_results"
quick=()
check=()
extra=()
while [ $# -gt 0 ]; do
    case "$1" in
        --bench) bench="$2"; shift 2 ;;
        --out) out="$2"; shift 2 ;;
        --quick) quick=(--quick); shift ;;
        --check) check=(--check); shift ;;
        --) shift; extra=("$@"); break ;;
        *) echo "benchmark_ompl.sh: unknown argument '$1'" >&2; exit 2 ;;
    esac
done
[ -x "$bench" ] || { echo "benchmark_ompl.sh: no bench_ompl at '$bench' (build it, or pass --bench)" >&2; exit 2; }
command -v ompl_benchmark_statistics >/dev/null ||
    { echo "benchmark_ompl.sh: ompl_benchmark_statistics not found (Debian package ompl-demos)" >&2; exit 2; }
# Debian's python3 has matplotlib; a pyenv python3 earlier on PATH may not.
python=/usr/bin/python3
[ -x "$python" ] || python=python3

rm -rf "$out/logs" "$out/results.db"
mkdir -p "$out/logs"
"$bench" "${quick[@]}" --out "$out/logs" "${extra[@]}"
ompl_benchmark_statistics "$out"/logs/*.log -d "$out/results.db" > "$out/statistics.txt"
"$python" "$here/benchmark_report.py" "$out/results.db" --out "$out" "${check[@]}"
