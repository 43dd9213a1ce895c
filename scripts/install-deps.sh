#!/usr/bin/env bash
# Installs the Debian packages cdbcm needs, skipping those already present.
# apt-get update runs only when something is missing. Needs root (or sudo).
set -euo pipefail

packages=(
  g++ cmake make                       # toolchain
  libeigen3-dev libboost-dev           # library dependencies
  doctest-dev libbenchmark-dev         # tests and benchmarks
  nlohmann-json3-dev                   # config and manifest files of the programs
  python3 python3-numpy python3-scipy python3-matplotlib  # plots and independent checks
  doxygen libjs-mathjax                # API reference (docs/Doxyfile.in), checked by the tests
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

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
