#!/usr/bin/env bash
# Installs what qpath needs on Debian 12, only what is missing: the compiler, CMake and the
# -dev packages of Eigen, CLI11, yaml-cpp, fmt, Catch2 v2, Ceres, Google Benchmark, zlib, zstd,
# lz4 and GeographicLib, gnuplot for plots, help2man and bash-completion for the man pages and
# completions, clang 14 with its sanitizer and libFuzzer runtimes, dpkg-dev for the Debian
# package, pybind11 with Debian's python3, numpy, pytest and matplotlib for the Python module,
# and Node.js with the MCAP reader used by the tests.
# With --test, also a single-node Slurm (slurmctld, slurmd, its client and munge), which the test
# suite starts on its own to run the sweep's array-job script (tests/cluster/check_slurm.sh).
# Uses sudo for apt-get when not run as root.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

packages=(cmake g++ make pkg-config libeigen3-dev libcli11-dev libyaml-cpp-dev libfmt-dev catch2
          libceres-dev libbenchmark-dev zlib1g-dev libzstd-dev liblz4-dev libedit-dev gnuplot-nox
          libgeographiclib-dev  # WGS-84 for QGroundControl missions
          help2man bash-completion  # man pages (built with help2man); bash completion (and its tests)
          clang-14 libclang-rt-14-dev  # clang: the sanitizer and libFuzzer tree (sanitize.sh)
          dpkg-dev  # dpkg-shlibdeps: the .deb's dependencies (cpack -G DEB)
          pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib  # Python module
          python3-jsonschema  # the JSON MCAP schemas checked by an independent validator (a test)
          parallel)  # GNU parallel: running a sweep's shards (share/cluster, and its test)
case "${1:-}" in
  "") ;;
  --test) packages+=(slurmctld slurmd slurm-client munge) ;;
  *) echo "usage: install-deps.sh [--test]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

if ((${#missing[@]})); then
  echo "qpath setup: installing ${missing[*]}" >&2
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ -x "$here/install-node-deps.sh" ]; then
  "$here/install-node-deps.sh"
fi
