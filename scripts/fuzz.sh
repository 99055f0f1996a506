#!/usr/bin/env bash
# Runs one libFuzzer target (fuzz/README.md):
#   scripts/fuzz.sh TARGET SECONDS     explore: TARGET (world_loader, urdf_loader, config or
#                                      checkpoint) for SECONDS, from a corpus that grows
#   scripts/fuzz.sh --ci TARGET        the CI check (ctest -L fuzz): a fixed number of
#                                      executions (FUZZ_RUNS, default per target below) with a
#                                      fixed seed (FUZZ_SEED, default 1) from a fresh corpus of
#                                      the shipped files. Bounded by executions, not seconds, and
#                                      seeded, so that a clean clone does close to the same work
#                                      on any machine (coverage still differs by a few edges from
#                                      run to run: timing inside the sanitizer runtime). A slow
#                                      machine stops at FUZZ_CAP_SECONDS (default 300).
# BUILD_DIR names a build configured with -DBRHPO_FUZZ=ON (default build-fuzz; scripts/fuzz.sh
# configures and builds it there with clang-14 and the sanitizers when it is missing). The corpus
# (BUILD_DIR/fuzz-corpus/TARGET) is seeded with the shipped files and the test inputs, and grows
# from run to run; a crash, hang (over 10 s) or leak is written to BUILD_DIR/fuzz-artifacts/TARGET/
# and the script exits non-zero. Put such an input under tests/fuzz/TARGET/ once it is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
fi
usage="usage: scripts/fuzz.sh TARGET SECONDS | scripts/fuzz.sh --ci TARGET"
target=${1:?$usage}
if [ "$ci" = 1 ]; then seconds=${FUZZ_CAP_SECONDS:-300}; else seconds=${2:?$usage}; fi
build=${BUILD_DIR:-build-fuzz}
case "$target" in
  world_loader | urdf_loader | config | checkpoint) ;;
  *) echo "scripts/fuzz.sh: unknown target '$target' (world_loader, urdf_loader, config, checkpoint)" >&2; exit 2 ;;
esac
if [ ! -x "$build/fuzz/fuzz_$target" ]; then
  if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
      -DCMAKE_CXX_COMPILER=clang++-14 -DBRHPO_FUZZ=ON -DBRHPO_SANITIZE=ON -DBRHPO_NATIVE=OFF \
      -DBRHPO_WERROR=OFF > /dev/null
  fi
  cmake --build "$build" --target "fuzz_$target" brhpo
fi

corpus="$build/fuzz-corpus/$target"
artifacts="$build/fuzz-artifacts/$target"
if [ "$ci" = 1 ]; then
  corpus="$build/fuzz-ci-corpus/$target"
  artifacts="$build/fuzz-ci-artifacts/$target"
  rm -rf "$corpus" "$artifacts"
fi
mkdir -p "$corpus" "$artifacts"
seed() {  # seed NAME PREFIX_BYTE_OCTAL FILE: the file's bytes, after a mode byte when given
  local out="$corpus/seed-$1"
  [ -f "$out" ] && return 0
  if [ -n "$2" ]; then { printf "\\$2"; cat "$3"; } > "$out"; else cp "$3" "$out"; fi
}
case "$target" in
  world_loader)
    for f in worlds/*.yaml tests/worlds/*.yaml tests/fuzz/world_loader/*; do seed "$(basename "$f")" "" "$f"; done ;;
  urdf_loader)
    for f in robots/models/*/*.urdf tests/fuzz/urdf_loader/*; do seed "$(basename "$f")" "" "$f"; done
    for f in robots/models/*/*.urdf; do seed "text-$(basename "$f")" 000 "$f"; done
    for f in $(find robots/models ../shared/testdata -name '*.obj' -o -name '*.stl' -o -name '*.dae' 2> /dev/null | LC_ALL=C sort | head -n 20); do
      case "$f" in *.stl) b=001 ;; *.obj) b=003 ;; *) b=005 ;; esac
      seed "mesh-$(basename "$f")" "$b" "$f"
    done ;;
  config)
    for f in tests/fuzz/config/* $(find bench/results -name config.txt | LC_ALL=C sort | head -n 20); do
      seed "$(echo "$f" | tr / _)" "" "$f"
    done ;;
  checkpoint)
    for f in tests/fuzz/checkpoint/*; do seed "$(basename "$f")" "" "$f"; done
    if [ ! -f "$corpus/seed-trained-a" ]; then
      # A real checkpoint of the fixture's configuration (fuzz/checkpoint_fuzz.cc), as written and
      # with its checksum to be recomputed after mutation.
      run=$(mktemp -d)
      ASAN_OPTIONS=detect_leaks=0 "$build/app/brhpo" train --world PointMaze --seed 3 --steps 600 \
        --set start_steps=300 --set eval_every=600 --set eval_episodes=1 --set record_episodes=0 \
        --set hidden_width=32 --set batch_size=32 --set low_replay=20000 --set high_replay=1000 \
        --set threads=1 --out "$run/r" > /dev/null
      seed trained-a 000 "$run/r/checkpoints/latest.ckpt"
      seed trained-b 001 "$run/r/checkpoints/latest.ckpt"
      rm -rf "$run"
    fi ;;
esac

# Executions of the CI check: about 20 s each on this project's 2-core machine.
case "$target" in
  world_loader) default_runs=20000 ;;
  urdf_loader) default_runs=1500 ;;
  config) default_runs=15000 ;;
  checkpoint) default_runs=5000 ;;
esac
if [ "$ci" = 1 ]; then
  limits=(-runs="${FUZZ_RUNS:-$default_runs}" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds")
  echo "fuzz_$target: ${FUZZ_RUNS:-$default_runs} executions, seed ${FUZZ_SEED:-1}, from $(find "$corpus" -type f | wc -l) corpus inputs"
else
  limits=(-max_total_time="$seconds")
  echo "fuzz_$target: $seconds s from $(find "$corpus" -type f | wc -l) corpus inputs"
fi
log="$artifacts/last-run.log"
# UBSan stops at its first report; LeakSanitizer ignores the leaks of Debian's libassimp 5.2 on
# malformed meshes (fuzz/lsan.supp says which), so that only our own leaks fail a run.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}
# assimp runs in a child process (robots/loader/mesh_loader.cc) whose memory the parent caps;
# libFuzzer's malloc hook would otherwise fire inside that child on a malformed file's huge
# request and write an artifact for a refusal that worked. The RSS limit still holds.
export BRHPO_MESH_MEMORY_MB=${BRHPO_MESH_MEMORY_MB:-512}
set +e
"$build/fuzz/fuzz_$target" "${limits[@]}" -timeout=10 -rss_limit_mb=4096 \
  -malloc_limit_mb=1000000 -max_len=1048576 -print_final_stats=1 -artifact_prefix="$artifacts/" \
  "$corpus" > "$log" 2>&1
status=$?
set -e
grep -E "^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb|SUMMARY)|Done [0-9]+ runs|Test unit written" "$log" || true
if [ "$status" -ne 0 ]; then
  tail -n 80 "$log"
  echo "fuzz_$target: FAILED (exit $status); the input is under $artifacts/, the log in $log" >&2
fi
exit "$status"
