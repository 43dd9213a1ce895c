#!/usr/bin/env bash
# Installs dependencies, builds cdbcm in Release and runs the main job: the ball mill on its small
# default case (preset `demo`: about 50 breakable pentagons and six 10 mm balls in a 5 cm drum at
# the paper's Froude number, 2 revolutions) with a progress bar, then draws its figures into
# mill_runs/demo/. Extra arguments go to cdbcm-mill (for example --set drum.revolutions=4).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "$(nproc)" --target cdbcm-mill
build/release/apps/cdbcm-mill --preset demo --output-dir mill_runs/demo "$@"
/usr/bin/python3 tools/plot_mill.py mill_runs/demo
