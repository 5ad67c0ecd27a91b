#!/usr/bin/env bash
# libFuzzer campaigns on the readers (fuzz/): scenario JSON, PGM, ROS map YAML, curve table,
# trajectory CSV. Builds the targets with clang (fuzzer + AddressSanitizer + UBSan) in build-fuzz/,
# only the libraries they need, then runs each target from a seed corpus of the shipped files.
#
# Usage: scripts/fuzz.sh --smoke                         each target a few seconds (CI)
#        scripts/fuzz.sh --campaign SECONDS [TARGET...]  each target (default: all) SECONDS;
#                                                        corpora kept and grown in build-fuzz/corpus
#        scripts/fuzz.sh --runs N [TARGET...]            each target until N executions, as --campaign
# Prints per target: executions, crashes, hangs (> 10 s per input), leaks, out-of-memory; a finding's
# input is kept in build-fuzz/findings/<target>/. Exits 1 when anything was found.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

mode="${1:-}"
case "$mode" in
    --smoke) limit=(-max_total_time=6) ;;
    --campaign) limit=(-max_total_time="${2:?usage: scripts/fuzz.sh --campaign SECONDS [TARGET...]}"); shift 2 ;;
    --runs) limit=(-runs="${2:?usage: scripts/fuzz.sh --runs N [TARGET...]}"); shift 2; mode=--campaign ;;
    *) echo "usage: scripts/fuzz.sh --smoke | --campaign SECONDS | --runs N" >&2; exit 2 ;;
esac

build=build-fuzz
all_targets=(scenario pgm map_yaml curve_table trajectory_csv)
targets=("${all_targets[@]}")
if [ "$mode" = --campaign ] && [ $# -gt 0 ]; then targets=("$@"); fi
declare -A max_len=([scenario]=65536 [pgm]=65536 [map_yaml]=4096 [curve_table]=4096 [trajectory_csv]=16384)

mkdir -p "$build"
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLASTMILE_FUZZ=ON \
    -DLASTMILE_BUILD_TESTS=OFF -DLASTMILE_BUILD_BENCHMARKS=OFF -DLASTMILE_BUILD_DEMOS=OFF > "$build/configure.log" \
    || { cat "$build/configure.log"; exit 2; }
cmake --build "$build" -j2 --target fuzz_make_table_seed $(printf 'fuzz_%s ' "${all_targets[@]}") > "$build/build.log" \
    || { tail -50 "$build/build.log"; exit 2; }

# Seed corpora: the shipped scenarios and map, the seed files in fuzz/seeds, a generated table.
seed() { mkdir -p "$build/corpus/$1"; shift; for f in "$@"; do cp "$f" "$build/corpus/${dir}/"; done; }
dir=scenario;       seed $dir scenarios/*.json scenarios/dynamic/*.json fuzz/seeds/*.json
dir=pgm;            seed $dir fuzz/seeds/*.pgm
dir=map_yaml;       seed $dir fuzz/seeds/*.yaml
dir=trajectory_csv; seed $dir fuzz/seeds/*.csv
mkdir -p "$build/corpus/curve_table"
"$build/fuzz/fuzz_make_table_seed" "$build/corpus/curve_table/small_table.bin"

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
found=0
printf '%-15s %12s %8s %8s %6s %6s %5s\n' target executions seconds crashes hangs leaks ooms
for t in "${targets[@]}"; do
    out="$build/findings/$t"
    rm -rf "$out"; mkdir -p "$out"
    log="$build/fuzz_$t.log"
    # The corpus is only read in smoke mode; a campaign grows it.
    corpus=("$build/corpus/$t")
    if [ "$mode" = --smoke ]; then mkdir -p "$build/smoke/$t"; rm -f "$build/smoke/$t"/*; corpus=("$build/smoke/$t" "$build/corpus/$t"); fi
    started=$SECONDS
    set +e
    "$build/fuzz/fuzz_$t" "${corpus[@]}" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 \
        -max_len="${max_len[$t]}" -print_final_stats=1 -artifact_prefix="$out/" < /dev/null > "$log" 2>&1
    set -e
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    crashes=$(find "$out" -name 'crash-*' | wc -l)
    hangs=$(find "$out" -name 'timeout-*' -o -name 'slow-unit-*' | wc -l)
    leaks=$(find "$out" -name 'leak-*' | wc -l)
    ooms=$(find "$out" -name 'oom-*' | wc -l)
    printf '%-15s %12s %8s %8s %6s %6s %5s\n' "$t" "${execs:-?}" $((SECONDS - started)) "$crashes" "$hangs" "$leaks" "$ooms"
    if [ $((crashes + hangs + leaks + ooms)) -gt 0 ] || [ -z "$execs" ]; then
        found=1
        tail -30 "$log"
    fi
done
exit $found
