#!/usr/bin/env bash
# Installs the Debian bookworm packages lastmile needs, and nothing when all are there.
# Run as root (or with sudo available). Usage: scripts/install-deps.sh
set -euo pipefail

packages=(
    build-essential cmake
    libompl-dev ompl-demos          # OMPL 1.5.2; ompl-demos ships ompl_benchmark_statistics
    libceres-dev                    # Ceres 2.1
    libfcl-dev                      # FCL 0.7
    libeigen3-dev
    libboost-dev libboost-program-options-dev
    nlohmann-json3-dev
    libyaml-cpp-dev                 # ROS map_server map YAML files
    libgtest-dev libbenchmark-dev
    libnlopt-cxx-dev                # SLSQP, the timing benchmark's baseline
    python3-matplotlib              # benchmark plots
    librsvg2-bin                    # rsvg-convert: --png pictures (optional)
    clang libclang-rt-14-dev        # libFuzzer targets (scripts/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} packages present"
    exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
