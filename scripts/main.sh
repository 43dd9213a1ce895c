#!/usr/bin/env bash
# Installs dependencies, builds cdbcm in Release and runs the main job: for now the cascading
# flow of 500 unbreakable pentagons in the paper's drum (2 revolutions, wall friction 0.8), with a progress bar,
# then draws its figures into out/03_drum_flow/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "$(nproc)" --target example_03_drum_flow
build/release/examples/03_drum_flow --particles 500 --wall-mu 0.8 --revolutions 2 --output-dir out/03_drum_flow "$@"
/usr/bin/python3 tools/plot_drum_flow.py out/03_drum_flow
