#!/usr/bin/env bash
# The README's two commands:
#   bash quickstart.sh demo   installs what is missing, builds, trains BrHPO on the default
#                             demo world and renders what the agent did
#   bash quickstart.sh test   the same set-up, then the whole test suite
# BUILD_DIR (default build) and JOBS (default: all cores) may be set in the environment.
set -euo pipefail
cd "$(dirname "$0")"
mode=${1:-}
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
case "$mode" in
  demo | test) ;;
  *) echo "usage: bash quickstart.sh demo|test" >&2; exit 2 ;;
esac

bash scripts/install-deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"

if [[ "$mode" == test ]]; then
  ctest --test-dir "$build" --output-on-failure --no-tests=error -j "$jobs"
  exit
fi

# The main job: BrHPO on PointMaze with the project's defaults (200,000 env steps, about 25
# minutes on one busy core, less on two idle ones; bench/README.md has what each seed reaches),
# then a video and a still of an evaluation episode of the final checkpoint, up to its first
# success.
out=runs/demo
rm -rf "$out"
"$build/app/brhpo" train --world PointMaze --steps 200000 --seed 1 --out "$out"
"$build/app/brhpo" render "$out" --episodes 1 --until-success -o "$out/pointmaze.mp4"
echo "demo: run directory $out (config.txt, train.csv, eval.csv, checkpoints/, trajectories/," \
  "pointmaze.mp4, pointmaze.png); brhpo plot $out -o curves.png draws its learning curves"
