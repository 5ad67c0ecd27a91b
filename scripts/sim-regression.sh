#!/usr/bin/env bash
# Closed-loop regression check: record `lastmile simulate` runs of every shipped dynamic scenario,
# or compare two recordings.
#
#   scripts/sim-regression.sh record LASTMILE_BINARY DIR   runs the matrix below into DIR
#   scripts/sim-regression.sh compare DIR_A DIR_B           exit 0 when every run's trace.csv and
#                                                          cycles.csv agree byte for byte apart from
#                                                          the wall-time column planning_ms
#
# The matrix: the 7 scenarios of scenarios/dynamic x seeds 1..5 (nominal), and x seeds 1..2 with
# each robustness flag (--miss-probability 0.2, --noise-scale 3, --occlusion). The simulator's
# planning budgets are counted work, so the same binary gives the same files on any host and load.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
    sed -n '2,9p' "$0" >&2
    exit 2
}

record() {
    local bin=$1 out=$2
    [[ -x $bin ]] || { echo "sim-regression: $bin is not an executable" >&2; exit 2; }
    mkdir -p "$out"
    local scenario name seed
    for scenario in scenarios/dynamic/*.json; do
        name=$(basename "$scenario" .json)
        for seed in 1 2 3 4 5; do
            run "$bin" "$scenario" "$out/nominal/${name}_$seed" --seed "$seed"
        done
        for seed in 1 2; do
            run "$bin" "$scenario" "$out/miss20/${name}_$seed" --seed "$seed" --miss-probability 0.2
            run "$bin" "$scenario" "$out/noise3x/${name}_$seed" --seed "$seed" --noise-scale 3
            run "$bin" "$scenario" "$out/occlusion/${name}_$seed" --seed "$seed" --occlusion
        done
    done
}

run() {
    local bin=$1 scenario=$2 dir=$3
    shift 3
    rm -rf "$dir"
    mkdir -p "$(dirname "$dir")"
    # Exit 1 (a collision or no first path) is a result to compare, not a failure of the recording.
    "$bin" simulate "$scenario" --out "$dir" "$@" > "$dir.json" 2> "$dir.stderr" || [[ $? -eq 1 ]]
}

# cycles.csv without its planning_ms column (the third).
without_wall_time() {
    awk -F, 'BEGIN { OFS = "," } { $3 = ""; print }' "$1"
}

compare() {
    local a=$1 b=$2 differ=0 runs=0 dir rel
    [[ -d $a && -d $b ]] || { echo "sim-regression: $a and $b must be recordings" >&2; exit 2; }
    while IFS= read -r dir; do
        rel=${dir#"$a"/}
        runs=$((runs + 1))
        if [[ ! -d $b/$rel ]]; then
            echo "missing in $b: $rel"
            differ=1
            continue
        fi
        if ! cmp -s "$a/$rel/trace.csv" "$b/$rel/trace.csv"; then
            echo "trace.csv differs: $rel"
            differ=1
        fi
        if ! cmp -s <(without_wall_time "$a/$rel/cycles.csv") <(without_wall_time "$b/$rel/cycles.csv"); then
            echo "cycles.csv differs: $rel"
            differ=1
        fi
    done < <(find "$a" -mindepth 2 -maxdepth 2 -type d | sort)
    echo "sim-regression: $runs runs compared, $([[ $differ -eq 0 ]] && echo "all identical" || echo "some differ")"
    return $differ
}

[[ $# -eq 3 ]] || usage
case $1 in
record) record "$2" "$3" ;;
compare) compare "$2" "$3" ;;
*) usage ;;
esac
