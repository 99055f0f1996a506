#!/usr/bin/env bash
# Checks that `--preset paper` reproduces an older build's behaviour bit for bit: trains the same
# short PointMaze run with both binaries and compares every column the two train.csv / eval.csv
# share (wall time and rate left out) and the recorded evaluation trajectories.
#
#   bench/preset_paper_check.sh OLD_BRHPO [NEW_BRHPO] [STEPS]
#
# OLD_BRHPO: a build from before the presets, e.g. of commit d3e9ade:
#   git worktree add /tmp/old d3e9ade && cmake -S /tmp/old -B /tmp/old/build -G Ninja \
#     -DBRHPO_BUILD_TESTS=OFF && cmake --build /tmp/old/build --target brhpo
# Both binaries must come from the same compiler and flags on the same CPU (bit identity holds
# per build and machine, not across CPUs).
set -euo pipefail
old=${1:?usage: bench/preset_paper_check.sh OLD_BRHPO [NEW_BRHPO] [STEPS]}
new=${2:-$(dirname "$0")/../build/app/brhpo}
steps=${3:-12000}
work=$(mktemp -d)
args=(--world PointMaze --seed 1 --steps "$steps" --set threads=1 --set eval_every=6000
  --set checkpoint_every=0)
"$old" train "${args[@]}" --out "$work/old" > "$work/old.log" 2>&1
"$new" train "${args[@]}" --preset paper --out "$work/new" > "$work/new.log" 2>&1

# Columns present in both files, by name, without the wall clock ones.
compare() {
  awk -F, -v other="$2" '
    BEGIN {
      getline hdr < other; n = split(hdr, h, ",")
      for (i = 1; i <= n; ++i) ocol[h[i]] = i
      rows = 0
      while ((getline line < other) > 0) { orow[++rows] = line }
    }
    NR == 1 {
      for (i = 1; i <= NF; ++i) if ($i in ocol && $i != "wall_s" && $i != "steps_per_s") keep[i] = $i
      next
    }
    {
      split(orow[NR - 1], o, ",")
      for (i in keep) {
        checked++
        if ($i != o[ocol[keep[i]]]) { print FILENAME ": row " NR - 1 " " keep[i] ": " $i " vs " o[ocol[keep[i]]]; bad++ }
      }
    }
    END {
      if (NR - 1 != rows) { print FILENAME ": " NR - 1 " rows vs " rows; bad++ }
      printf "%s: %d values compared, %d differ\n", FILENAME, checked, bad
      exit bad > 0
    }' "$1"
}
status=0
compare "$work/old/train.csv" "$work/new/train.csv" || status=1
compare "$work/old/eval.csv" "$work/new/eval.csv" || status=1
for f in "$work"/old/trajectories/*.json; do
  cmp -s "$f" "$work/new/trajectories/$(basename "$f")" || { echo "differs: $(basename "$f")"; status=1; }
done
echo "trajectories compared: $(ls "$work"/old/trajectories | wc -l)"
[ $status -eq 0 ] && echo "preset paper: bit-identical to $old over $steps steps" || echo "preset paper: DIFFERS (runs kept in $work)"
[ $status -eq 0 ] && rm -rf "$work"
exit $status
