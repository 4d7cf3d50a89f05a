#!/usr/bin/env bash
# Coverage-guided fuzzing of choreo's readers (docs/testing.md, "Fuzzing"): builds fuzz/ with
# clang and libFuzzer (+ ASan and UBSan), makes seed inputs with the release build's own writers,
# and runs each target for SECONDS (default 20). Any finding (a crash, a sanitizer report, an
# exception other than choreo::Error, a hang, a memory blow-up) fails the run; its input is left
# in build-fuzz/findings/.
#   scripts/fuzz.sh [RELEASE_BUILD_DIR (default build-check)] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
release=$(realpath "${1:-build-check}")
seconds=${2:-20}
out=build-fuzz
choreo="$release/choreo"
[[ -x "$choreo" ]] || { echo "fuzz: $choreo not built" >&2; exit 1; }

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# No build type: fuzz/CMakeLists.txt sets the only optimisation and debug flags (-O1, line tables).
cmake -S fuzz -B "$out" -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_COMPILER=clang++ \
  -DCHOREO_LIBRARY_DIR="$release" "${launcher[@]}" >/dev/null
cmake --build "$out" -j "$(nproc)"

# Seeds: a small synthetic corpus and database written by choreo itself, plus fuzz/corpus/<target>.
seeds="$out/seeds"
rm -rf "$seeds" "$out/findings"
mkdir -p "$seeds"/{pickle,npz,bvh,csv_manifest,database_manifest,wav} "$out/findings"
"$choreo" synth -q -o "$seeds/synth" --songs 2 --dances-per-song 1 --seconds 2
"$choreo" index -q -o "$seeds/db" "$seeds/synth" --clusters 4 --pca 4 >/dev/null
# At 5 fps a 2 s dance is 10 frames: seeds of a few kB, which libFuzzer mutates fast.
for pkl in "$seeds"/synth/motions/*.pkl; do
  name=$(basename "$pkl" .pkl)
  for format in pickle:pkl npz:npz bvh:bvh; do
    "$choreo" convert -q "$pkl" "$seeds/${format%%:*}/$name.${format##*:}" --fps 5
  done
done
cp "$seeds/db/manifest.json" "$seeds/database_manifest/"
for target in pickle npz bvh csv_manifest database_manifest wav; do
  if [[ -d "fuzz/corpus/$target" ]]; then cp fuzz/corpus/"$target"/* "$seeds/$target/"; fi
done

scratch_base=/dev/shm
[[ -d $scratch_base ]] || scratch_base=${TMPDIR:-/tmp}
failed=0
for target in pickle npz bvh csv_manifest database_manifest wav; do
  mkdir -p "$out/corpus/$target"
  log="$out/$target.log"
  scratch=$(mktemp -d "$scratch_base/choreo-fuzz.XXXXXX")  # the target's input files
  if CHOREO_FUZZ_SCRATCH="$scratch" "$out/${target}_fuzzer" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 -artifact_prefix="$out/findings/$target-" \
    "$out/corpus/$target" "$seeds/$target" >"$log" 2>&1; then
    status=ok
  else
    status=FINDING
    failed=1
  fi
  rm -rf "$scratch"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  echo "fuzz $target: $status, ${runs:-?} executions in ${seconds} s ($log)"
  if [[ $status != ok ]]; then grep -m 20 -E "ERROR|runtime error|terminate|Test unit" "$log" || true; fi
done
exit $failed
