#!/usr/bin/env bash
# The OMPL benchmark pipeline: bench_ompl logs -> ompl_benchmark_statistics SQLite -> Fig. 6(b) + table.
# Usage: scripts/benchmark_ompl.sh [--bench PATH/bench_ompl] [--out DIR] [--quick] [--check]
#                                  [--headings "90 80 ..."] [--worlds "corridor_90 ..."] [-- bench args...]
#   default bench: build/benchmarks/ompl/bench_ompl; default out: ompl_benchmark_results
#   --check: fail unless the database has rows of every planner and the figure/table exist (CI).
#
# Every (experiment, planner group) runs in its own bench_ompl process, so that a crash inside
# OMPL 1.5.2 (its Dubins solver asserts on some pose pairs, docs/ompl-benchmark.md) costs one log,
# not the campaign. A process that dies on a signal is run once more with another OMPL seed
# (--seed 1000 + the default 42; the worlds do not depend on it); what happened is written to
# DIR/processes.txt. The exit status is 1 when a log is still missing after the retry.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bench="$here/../build/benchmarks/ompl/bench_ompl"
out="ompl_benchmark_results"
quick=()
check=()
extra=()
headings="90 80 70 60 50 40 30 20 10 0"
worlds="corridor_90 parking_lot grid_map"
while [ $# -gt 0 ]; do
    case "$1" in
        --bench) bench="$2"; shift 2 ;;
        --out) out="$2"; shift 2 ;;
        --quick) quick=(--quick); headings="90 40 0"; shift ;;
        --check) check=(--check); shift ;;
        --headings) headings="$2"; shift 2 ;;
        --worlds) worlds="$2"; shift 2 ;;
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

rm -rf "$out/logs" "$out/results.db" "$out/processes.txt" "$out/bench.out"
mkdir -p "$out/logs"
experiments=()
for h in $headings; do experiments+=("--headings $h --extra-worlds none"); done
for w in $worlds; do experiments+=("--headings none --extra-worlds $w"); done
missing=0
started=$(date +%s)
for ex in "${experiments[@]}"; do
    for group in lastmile reedsshepp dubins reference; do
        # shellcheck disable=SC2086 # $ex is a list of options on purpose
        args=("${quick[@]}" --out "$out/logs" "${extra[@]}" $ex --groups "$group")
        status=0
        "$bench" "${args[@]}" >>"$out/bench.out" 2>&1 || status=$?
        if [ "$status" -ge 128 ]; then
            echo "$ex --groups $group: died on signal $((status - 128)), rerun with --seed 1042" >>"$out/processes.txt"
            status=0
            "$bench" "${args[@]}" --seed 1042 >>"$out/bench.out" 2>&1 || status=$?
        fi
        if [ "$status" -ne 0 ]; then
            echo "$ex --groups $group: FAILED (exit $status), its log is missing" >>"$out/processes.txt"
            missing=1
        else
            echo "$ex --groups $group: ok" >>"$out/processes.txt"
        fi
        printf '\rbenchmark_ompl.sh: %d logs, %d s' "$(find "$out/logs" -name '*.log' | wc -l)" \
            "$(($(date +%s) - started))" >&2
    done
done
echo >&2
grep -v ': ok$' "$out/processes.txt" >&2 || true
ompl_benchmark_statistics "$out"/logs/*.log -d "$out/results.db" > "$out/statistics.txt"
"$python" "$here/benchmark_report.py" "$out/results.db" --out "$out" "${check[@]}"
exit "$missing"
