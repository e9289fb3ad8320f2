#!/usr/bin/env bash
# Installs every Debian 12 package dualpeg needs (build, tests, plots, documentation, fuzzing).
# Quick no-op when everything is present. Run as root (or with sudo available).
# Usage: scripts/setup.sh [--bench]   (--bench adds the SymPy baseline of benchmarks/)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libginac-dev coinor-libipopt-dev libnlopt-cxx-dev libnlopt-dev
  catch2 libbenchmark-dev libcli11-dev libtomlplusplus-dev libfmt-dev nlohmann-json3-dev
  gnuplot-nox
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib  # python/ bindings, tests/python, examples/python
  python3-distributed  # tolerance: dualpeg.tolerance(study, client) on Dask, its LocalCluster test
  python3-sphinx python3-myst-parser furo doxygen python3-breathe  # docs/: the site, the man pages
)
if [[ "${1:-}" == "--bench" ]]; then packages+=(python3-sympy); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then exit 0; fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
