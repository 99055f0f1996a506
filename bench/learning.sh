#!/usr/bin/env bash
# Learning evidence (issue 6): trains BrHPO and flat SAC with fixed budgets and seeds and writes
# a results table computed from each run's eval.csv and train.csv. A benchmark, not a test.
#
#   bench/learning.sh                     # every task, both algorithms, the budgets below
#   bench/learning.sh PointMaze           # one task (names: PointMaze Reacher3D AntMazeSmall)
#   bench/learning.sh --table             # only rebuild the table from existing runs
#
# Environment: BRHPO (binary, default build/app/brhpo), OUT (default runs/learning),
# ALGOS (default "brhpo sac"), SEED (default 1), THREADS (update threads, default 1 so that two
# runs can share a 2-core machine), and STEPS_<task> to change a budget. A run directory that
# already holds a finished run of the same budget is not trained again.
#
# Table columns (bench/README.md): final success = success of the last evaluation;
# steps to 50 % = first evaluation step with success >= 0.5 ("-" if never); mean R = mean
# reachability of the last evaluation's subtasks (lower is better; "-" for flat SAC); closest =
# the smallest mean final distance of any evaluation and its step; wall =
# training wall time; steps/s = env steps / wall time (evaluations included).
set -euo pipefail
cd "$(dirname "$0")/.."

BRHPO=${BRHPO:-build/app/brhpo}
OUT=${OUT:-runs/learning}
ALGOS=${ALGOS:-"brhpo sac"}
SEED=${SEED:-1}
THREADS=${THREADS:-1}
# Budgets (env steps) and evaluation periods, sized for a shared 2-core machine: far below
# the paper's 3M (mazes) and 500k (arm) steps.
STEPS_PointMaze=${STEPS_PointMaze:-200000}
STEPS_Reacher3D=${STEPS_Reacher3D:-200000}
STEPS_AntMazeSmall=${STEPS_AntMazeSmall:-1000000}
EVAL_PointMaze=10000
EVAL_Reacher3D=10000
EVAL_AntMazeSmall=25000

TASKS=()
TABLE_ONLY=0
for a in "$@"; do
  case "$a" in
    --table) TABLE_ONLY=1 ;;
    PointMaze | Reacher3D | AntMazeSmall) TASKS+=("$a") ;;
    *) echo "learning.sh: unknown argument '$a' (tasks: PointMaze Reacher3D AntMazeSmall, or --table)" >&2; exit 2 ;;
  esac
done
[ ${#TASKS[@]} -eq 0 ] && TASKS=(PointMaze Reacher3D AntMazeSmall)

budget() { local v="STEPS_$1"; echo "${!v}"; }
eval_every() { local v="EVAL_$1"; echo "${!v}"; }

if [ "$TABLE_ONLY" = 0 ]; then
  mkdir -p "$OUT"
  for task in "${TASKS[@]}"; do
    for algo in $ALGOS; do
      dir="$OUT/$task-$algo-s$SEED"
      steps=$(budget "$task")
      if [ -f "$dir/eval.csv" ] && grep -q "^steps = $steps\$" "$dir/config.txt" 2>/dev/null &&
        [ "$(tail -n 1 "$dir/eval.csv" | cut -d, -f1)" -ge "$steps" ] 2>/dev/null; then
        echo "== $task $algo: already done ($dir)"
        continue
      fi
      rm -rf "$dir"
      echo "== $task $algo seed $SEED: $steps steps -> $dir"
      "$BRHPO" train --world "$task" --algo "$algo" --seed "$SEED" --steps "$steps" \
        --set threads="$THREADS" --set eval_every="$(eval_every "$task")" --out "$dir" \
        > "$dir.log" 2>&1
      tail -n 2 "$dir.log"
    done
  done
fi

# ---- The table (from the run directories only) ----
table="$OUT/table.md"
{
  echo "| task | algo | seed | steps | final success | steps to 50 % | mean R (last eval) | final distance | closest (step) | wall | env steps/s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for task in PointMaze Reacher3D AntMazeSmall; do
    for algo in $ALGOS; do
      dir="$OUT/$task-$algo-s$SEED"
      [ -f "$dir/eval.csv" ] || continue
      awk -F, -v task="$task" -v algo="$algo" -v seed="$SEED" -v train="$dir/train.csv" '
        NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
        {
          step = $col["step"]; s = $col["success"]
          if (half == "" && s >= 0.5) half = step
          last_step = step; last_s = s; last_r = $col["reachability"]; last_d = $col["final_distance"]
          if (min_step == "" || last_d < min_d) { min_d = last_d; min_step = step }
        }
        END {
          # Wall time and rate of training from the last train.csv row.
          while ((getline line < train) > 0) {
            n = split(line, f, ",")
            if (!header) { for (i = 1; i <= n; ++i) tcol[f[i]] = i; header = 1; continue }
            wall = f[tcol["wall_s"]]; tstep = f[tcol["step"]]
          }
          r = (algo == "sac" || last_r == "nan" || last_r == "") ? "-" : sprintf("%.3f", last_r)
          printf "| %s | %s | %s | %d | %.2f | %s | %s | %.2f | %.2f (%d) | %dh%02dm | %.0f |\n", task, algo,
            seed, last_step, last_s, (half == "" ? "-" : half), r, last_d, min_d, min_step,
            int(wall / 3600), int(wall / 60) % 60, (wall > 0 ? tstep / wall : 0)
        }' "$dir/eval.csv"
    done
  done
} > "$table"
cat "$table"
echo "(table written to $table; load now: $(cut -d' ' -f1-3 /proc/loadavg))"
