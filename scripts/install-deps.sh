#!/usr/bin/env bash
# Installs the Debian packages cdbcm needs, skipping those already present.
# apt-get update runs only when something is missing. Needs root (or sudo).
#
#   scripts/install-deps.sh                 what the build, the tests and CI need
#   scripts/install-deps.sh --comparisons   also the other engines that docs/performance.md
#                                           compares against: python3-siconos (for
#                                           tools/compare_siconos.py) and libbox2d-dev
set -euo pipefail

comparisons=0
for arg in "$@"; do
  case "$arg" in
    --comparisons) comparisons=1 ;;
    -h | --help)
      sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "install-deps: unknown option '$arg' (see --help)" >&2
      exit 2
      ;;
  esac
done

packages=(
  g++ cmake make                       # toolchain
  clang                                # second compiler: CI checks the physics under both
  libeigen3-dev libboost-dev           # library dependencies
  doctest-dev libbenchmark-dev         # tests and benchmarks
  nlohmann-json3-dev                   # config and manifest files of the programs
  libcli11-dev                         # command lines of the programs and examples (not the headers)
  python3 python3-numpy python3-scipy python3-matplotlib  # plots and independent checks
  doxygen libjs-mathjax                # API reference (docs/Doxyfile.in), checked by the tests
)
if [ "$comparisons" -eq 1 ]; then
  packages+=(python3-siconos libbox2d-dev)  # opt-in: the comparisons of docs/performance.md
fi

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
