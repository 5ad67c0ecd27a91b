#!/usr/bin/env bash
# Installs what is missing, builds lastmile (Release) and runs the whole test suite.
# Usage: scripts/test.sh [--sanitize]   (--sanitize: AddressSanitizer + UBSan build in build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

if [ "${1:-}" = "--sanitize" ]; then
    build=build-asan
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLASTMILE_SANITIZE=ON \
          -DLASTMILE_BUILD_BENCHMARKS=OFF -DLASTMILE_WERROR=ON
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
    build=build
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLASTMILE_WERROR=ON
fi
cmake --build "$build" -j2
ctest --test-dir "$build" --output-on-failure -j2
