#!/usr/bin/env bash
# Installs the Debian packages flocksim needs, only those that are missing
# (libpagmo-dev: pagmo2's CMA-ES for `flocksim tune`, docs/tune.md;
# libsuitesparse-dev: CHOLMOD for λ₂ of large swarms, with libopenblas0-serial
# as its BLAS, docs/metrics.md#cost).
# `deps.sh --test` adds what the test suite needs on top (Chromium for the
# viewer's browser tests; clang 14 and its libFuzzer/sanitizer runtimes for
# scripts/fuzz.sh; Open MPI for flocksim-mpi and its tests, and Slurm with munge
# for the one-host cluster of tests/cluster/slurm_test.py, docs/cluster.md;
# dpkg-dev, whose dpkg-shlibdeps lists the Debian package's library Depends;
# pytest for the tests of the Python module flocksim, docs/python.md, which
# pybind11-dev and python3-dev of the main list build). pandas is in the main
# list: the module's to_dataframe(), the README and examples/python use it.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libspectra-dev libsuitesparse-dev libopenblas0-serial libhdf5-dev zlib1g-dev libchipmunk-dev
  libpagmo-dev
  python3-matplotlib python3-numpy python3-scipy python3-yaml python3-h5py python3-pandas
  pybind11-dev python3-dev
)
# The viewer bundle is built with Node.js and npm; machines of this kind ship
# them outside Debian's packages, so Debian's are installed only when absent.
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
[ "${1:-}" = "--test" ] && packages+=(chromium clang-14 libclang-rt-14-dev libopenmpi-dev openmpi-bin slurm-wlm munge dpkg-dev
  python3-pytest)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "flocksim: installing missing Debian packages: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
