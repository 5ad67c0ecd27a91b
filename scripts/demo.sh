#!/usr/bin/env bash
# Installs what is missing, builds lastmile (Release) and runs the main job on its built-in
# default, writing its picture into out/. Usage: scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target lastmile
mkdir -p out
./build/demos/lastmile curves --out out/curves.bin --export out/curves.csv --svg out/curves.svg
echo "demo: wrote out/curves.svg (the curve library, as the paper's Fig. 5(b))"
