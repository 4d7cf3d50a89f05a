#!/usr/bin/env bash
# Installs the Debian 12 packages choreo needs to build, test and preview. Idempotent: installs
# only what is missing, and does nothing (not even apt-get update) when everything is present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libtbb-dev libeigen3-dev libflann-dev liblz4-dev
  libhdf5-dev hdf5-tools libsndfile1-dev libsoxr-dev libfftw3-dev zlib1g-dev libxxhash-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libcairo2-dev
  clang-format
  openmpi-bin libopenmpi-dev  # `mpirun -n R choreo index/batch` (CHOREO_MPI, docs/scale.md)
  python3 python3-numpy python3-h5py  # tests load what choreo writes with pickle, numpy, h5py
  pybind11-dev python3-dev python3-pytest  # `import choreo` (docs/python.md) and its tests
  python3-setuptools python3-wheel python3-pip  # its `pip install --no-build-isolation .`
  chromium                # tests open the HTML preview in headless Chromium
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup-debian: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
