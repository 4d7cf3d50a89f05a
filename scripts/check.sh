#!/usr/bin/env bash
# The test command (README.md, and .ci/run through it): the folder-include and formatting checks,
# a warnings-as-errors release build with every test, then an AddressSanitizer +
# UndefinedBehaviorSanitizer build with every test again, then coverage-guided fuzzing of the readers
# (scripts/fuzz.sh, about 20 s per target).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
# ccache when it is installed: a developer's rebuilds hit it; CI's clean machine pays the full
# compile either way (docs/architecture.md, "Build", has the stage times).
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

echo "== folder includes (docs/architecture.md, \"Folders\") =="
scripts/check_includes.sh

echo "== clang-format (.clang-format) =="
find core storage mpi preview synth eval indexer search cli python bench tests fuzz \( -name '*.cpp' -o -name '*.h' \) -print0 |
  xargs -0 clang-format --dry-run --Werror

echo "== release build (warnings are errors) =="
cmake -S . -B build-check -DCMAKE_BUILD_TYPE=Release -DCHOREO_WERROR=ON "${launcher[@]}"
cmake --build build-check -j "$jobs"
ctest --test-dir build-check --output-on-failure -j "$jobs"

echo "== ASan + UBSan build =="
# -O1 -g1: ASan's and UBSan's reports keep function, file and line (-g1 is GCC's line tables),
# and a file compiles in 38-47 % less CPU than at RelWithDebInfo's -O2 -g (docs/architecture.md).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCHOREO_WERROR=ON -DCHOREO_SANITIZE=ON -DCHOREO_BUILD_BENCH=OFF "${launcher[@]}"
cmake --build build-asan -j "$jobs"
# Tests labelled `tools` drive outside programs (Blender, the glTF validator, mpirun, Python) on
# choreo's outputs: the release pass runs them; under ASan they would check nothing new.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE '^tools$'

echo "== fuzzing the readers (libFuzzer + ASan + UBSan, scripts/fuzz.sh) =="
scripts/fuzz.sh build-check 20

echo "== all tests passed in both builds, no fuzz finding =="
