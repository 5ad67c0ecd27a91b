#!/usr/bin/env bash
# Installs what is missing, builds lastmile (Release) and runs the main job on its built-in
# default: `lastmile plan` on the paper's random disk world (seed 1), writing the trajectory and
# the picture of the trees, samples and path into out/; then a closed-loop run of the Cross
# scenario (`lastmile simulate`) and the curve library's picture.
# Usage: scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target lastmile
mkdir -p out
./build/demos/lastmile plan --out out/plan.csv --svg out/plan.svg --time-limit 10
./build/demos/lastmile simulate --out out/cross
./build/demos/lastmile curves --svg out/curves.svg
echo "demo: wrote out/plan.svg (trees, samples and path, as the paper's Fig. 6(a)), out/plan.csv,"
echo "      out/cross/ (closed-loop run of Cross: run.svg, trace.csv, metrics.json) and out/curves.svg"
