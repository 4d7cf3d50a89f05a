#!/usr/bin/env bash
# Installs the Debian 12 packages choreo needs to build, test and preview, and the Khronos
# glTF-Validator (npm package, into build-tools/gltf-validator: git ignores build*/). Idempotent:
# installs only what is missing, and does nothing (not even apt-get update) when everything is
# present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libtbb-dev libeigen3-dev libflann-dev liblz4-dev
  libhdf5-dev hdf5-tools libsndfile1-dev libmpg123-dev libsoxr-dev libfftw3-dev zlib1g-dev libzip-dev libxxhash-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libcairo2-dev
  clang-format
  clang libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer (libclang_rt.fuzzer) with ASan + UBSan
  openmpi-bin libopenmpi-dev  # `mpirun -n R choreo index/batch` (CHOREO_MPI, docs/scale.md)
  python3 python3-numpy python3-h5py  # tests load what choreo writes with pickle, numpy, h5py
  pybind11-dev python3-dev python3-pytest  # `import choreo` (docs/python.md) and its tests
  python3-setuptools python3-wheel python3-pip  # its `pip install --no-build-isolation .`
  chromium                # tests open the HTML preview in headless Chromium
  blender                 # tests import choreo's BVH, glTF and FBX (scripts/blender_joints.py)
  nodejs                  # tests run the glTF validator (scripts/gltf_validate.js)
)

# The glTF validator's version is pinned so that its verdicts do not change under the tests.
validator_version=2.0.0-dev.3.10
validator_dir="$(cd "$(dirname "$0")/.." && pwd)/build-tools/gltf-validator"
install_validator() {
  if [ -f "$validator_dir/node_modules/gltf-validator/package.json" ] &&
    grep -q "\"version\": \"$validator_version\"" \
      "$validator_dir/node_modules/gltf-validator/package.json"; then
    echo "setup-debian: gltf-validator $validator_version present"
    return
  fi
  echo "setup-debian: installing gltf-validator $validator_version into $validator_dir"
  mkdir -p "$validator_dir"
  npm install --prefix "$validator_dir" --no-audit --no-fund "gltf-validator@$validator_version"
}

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
# Debian's nodejs comes without npm (the package `npm`); NodeSource's nodejs includes it.
if ! command -v npm >/dev/null; then missing+=(npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#packages[@]} packages present"
  install_validator
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup-debian: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_validator
