#!/usr/bin/env bash
# Installs what is missing, builds lastmile (Release) and runs the whole test suite.
# Usage: scripts/test.sh [--sanitize | --tsan]
#   --sanitize: AddressSanitizer + UBSan build in build-asan/, the whole suite except seeds 2 and 3
#               of the judged closed-loop runs, the closed-loop behaviour tests (ClosedLoop.*) and
#               the judged robustness runs but Pedestrian with missed detections and with occlusion
#               (the van hides the pedestrian), the cheapest of each: the Release suite runs them
#               all; under the sanitizers seed 1 of every scenario drives the same loop and simulator
#               code for a fraction of the time, and the two robustness runs keep the paths a
#               condition adds (dropped reports and the tracks that coast through them and are
#               deleted; the line of sight, the phantom and the creep); noise3x only scales the noise
#               every run draws
#   --tsan:     ThreadSanitizer build in build-tsan/ of the replanning loop's tests only: the state
#               machine's background replans with injected planners, planScenario, the loop's
#               pieces, and one simulated closed-loop run (Cross) with CurveBiRRT replanning in the
#               background; the other simulated runs take minutes each under TSan
set -euo pipefail
cd "$(dirname "$0")/.."

# Sanitizer builds keep line tables only (-g1): reports still name functions, files and lines, and the
# build takes a fifth less time than with full debug information.
sanitizer_flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
                 -DLASTMILE_BUILD_BENCHMARKS=OFF -DLASTMILE_WERROR=ON)

bash scripts/install-deps.sh

if [ "${1:-}" = "--tsan" ]; then
    build=build-tsan
    cmake -S . -B "$build" "${sanitizer_flags[@]}" -DLASTMILE_SANITIZE_THREAD=ON
    cmake --build "$build" -j2 --target replanning_tests
    export TSAN_OPTIONS=halt_on_error=1
    "$build/tests/replanning/replanning_tests" --gtest_filter='-ClosedLoop.*'
    "$build/tests/replanning/replanning_tests" --gtest_filter='ClosedLoop.CrossYieldsToTheOncomingCarAndReachesTheGoal'
    exit 0
fi

if [ "${1:-}" = "--sanitize" ]; then
    build=build-asan
    cmake -S . -B "$build" "${sanitizer_flags[@]}" -DLASTMILE_SANITIZE=ON
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    exclude=(-E 'ClosedLoopJudged\..*_seed[23]|^ClosedLoop\.|/(cross|bypass)_miss20_|_noise3x_|/(bypass|blocked)_occlusion_')
else
    build=build
    exclude=()
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLASTMILE_WERROR=ON
fi
cmake --build "$build" -j2
# A skipped test fails the run: every dependency is installed above, so a skip hides a check.
ctest --test-dir "$build" --output-on-failure -j2 "${exclude[@]}" | tee "$build/ctest.log"
if grep -q '(Skipped)' "$build/ctest.log"; then
    echo "scripts/test.sh: a test skipped (listed above as Skipped); every test must run" >&2
    exit 1
fi
