#!/usr/bin/env bash
# Learning evidence: trains BrHPO and flat SAC with fixed budgets and seeds, resumes what an
# earlier sitting left unfinished, and prints tables computed from each run's eval.csv and
# train.csv. A benchmark, not a test.
#
#   bench/learning.sh suite [TASK...]       # the suite below (all tasks, or the ones named)
#   bench/learning.sh run TASK ALGO SEED    # one run of it
#   bench/learning.sh table                 # only the tables, from the runs already there
#   bench/learning.sh collect               # copy every run's small files (config.txt,
#                                           #   eval.csv, train.csv) to bench/results/learning/
#   bench/learning.sh TASK...               # compatibility: seed $SEED of brhpo and sac
#
# The suite (the learning targets of bench/README.md; success = success_final, the paper's measure):
#   PointMaze     200k   brhpo seeds 1-5
#   AntMazeSmall  1M     brhpo and sac, seeds 1-3
#   AntMaze       2M     brhpo, seeds 1-2
#   Reacher3D     200k   brhpo and sac, seeds 1-3
# A 2-core machine does this over several sittings: every run checkpoints (checkpoint_every
# below) and a run directory with a checkpoint short of its budget is continued with
# `brhpo train --resume`; a finished one is skipped.
#
# Environment: BRHPO (binary, default build/app/brhpo), OUT (default runs/learning), JOBS
# (runs at once, default 2), THREADS (update threads per run, default 1), SEED (for the
# compatibility form, default 1), EXTRA (more `--set k=v` words for every new run, e.g. a
# trial setting), and STEPS_<task> to change a budget.
#
# Tables (written to $OUT/table.md):
#   per run: final = mean success_final of the last three evaluations (any-step success
#     beside it), first = first evaluation step with success_final >= 0.5, mean R and final
#     distance of the last three evaluations, wall time and env steps/s;
#   per task and algorithm: mean +- standard error over the seeds of the per-run figures.
set -euo pipefail
cd "$(dirname "$0")/.."

BRHPO=${BRHPO:-build/app/brhpo}
OUT=${OUT:-runs/learning}
JOBS=${JOBS:-2}
THREADS=${THREADS:-1}
SEED=${SEED:-1}
EXTRA=${EXTRA:-}
STEPS_PointMaze=${STEPS_PointMaze:-200000}
STEPS_AntMazeSmall=${STEPS_AntMazeSmall:-1000000}
STEPS_AntMaze=${STEPS_AntMaze:-2000000}
STEPS_Reacher3D=${STEPS_Reacher3D:-200000}
EVAL_PointMaze=10000
EVAL_AntMazeSmall=25000
EVAL_AntMaze=50000
EVAL_Reacher3D=10000
CKPT_PointMaze=10000
CKPT_AntMazeSmall=25000
CKPT_AntMaze=50000
CKPT_Reacher3D=10000
ALL_TASKS=(PointMaze AntMazeSmall AntMaze Reacher3D)

var() { local v="$1_$2"; echo "${!v}"; }
seeds_of() { case "$1" in PointMaze) echo 1 2 3 4 5 ;; AntMaze) echo 1 2 ;; *) echo 1 2 3 ;; esac; }
algos_of() { case "$1" in PointMaze | AntMaze) echo brhpo ;; *) echo brhpo sac ;; esac; }
known_task() { local t; for t in "${ALL_TASKS[@]}"; do [ "$t" = "$1" ] && return 0; done; return 1; }

last_step() { tail -n 1 "$1/eval.csv" 2> /dev/null | cut -d, -f1; }

# One run: fresh, resumed, or skipped when done.
run_one() {
  local task=$1 algo=$2 seed=$3
  local dir="$OUT/$task-$algo-s$seed" steps
  steps=$(var STEPS "$task")
  mkdir -p "$OUT"
  if [ -f "$dir/eval.csv" ] && [ "$(last_step "$dir")" -ge "$steps" ] 2> /dev/null; then
    echo "== $task $algo s$seed: done ($dir)"
    return 0
  fi
  if [ -f "$dir/checkpoints/latest.ckpt" ]; then
    echo "== $task $algo s$seed: resuming at step $(last_step "$dir") -> $steps ($dir)"
    "$BRHPO" train --resume "$dir" --steps "$steps" >> "$dir.log" 2>&1 || {
      echo "== $task $algo s$seed: FAILED (see $dir.log)"
      return 1
    }
  else
    rm -rf "$dir"
    echo "== $task $algo s$seed: $steps steps -> $dir"
    local sets=(--set threads="$THREADS" --set eval_every="$(var EVAL "$task")"
      --set checkpoint_every="$(var CKPT "$task")")
    local w
    for w in $EXTRA; do sets+=(--set "$w"); done
    "$BRHPO" train --world "$task" --algo "$algo" --seed "$seed" --steps "$steps" \
      "${sets[@]}" --out "$dir" > "$dir.log" 2>&1 || {
      echo "== $task $algo s$seed: FAILED (see $dir.log)"
      return 1
    }
  fi
  echo "== $task $algo s$seed: $(grep '^eval' "$dir.log" | tail -n 1)"
}

# Per-run figures, one line each: task algo seed steps final any first R dist wall rate
run_figures() {
  local dir=$1 task=$2 algo=$3 seed=$4
  awk -F, -v task="$task" -v algo="$algo" -v seed="$seed" -v train="$dir/train.csv" '
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    {
      n++; step[n] = $col["step"]; fin[n] = $col["success_final"]; any[n] = $col["success"]
      r[n] = $col["reachability"]; d[n] = $col["final_distance"]
      if (first == "" && fin[n] >= 0.5) first = step[n]
    }
    END {
      if (n == 0) exit
      m = n < 3 ? n : 3; sf = sa = sr = sd = 0; rn = 0
      for (i = n - m + 1; i <= n; ++i) {
        sf += fin[i]; sa += any[i]; sd += d[i]
        if (r[i] != "nan" && r[i] != "") { sr += r[i]; rn++ }
      }
      while ((getline line < train) > 0) {
        k = split(line, f, ",")
        if (!header) { for (i = 1; i <= k; ++i) tcol[f[i]] = i; header = 1; continue }
        wall = f[tcol["wall_s"]]; tstep = f[tcol["step"]]
      }
      printf "%s %s %s %d %.3f %.3f %s %s %.3f %.0f %.0f\n", task, algo, seed, step[n], sf / m,
        sa / m, (first == "" ? "-" : first), (rn > 0 ? sprintf("%.3f", sr / rn) : "-"), sd / m,
        wall, (wall > 0 ? tstep / wall : 0)
    }' "$dir/eval.csv"
}

tables() {
  local figures="$OUT/figures.txt" table="$OUT/table.md"
  : > "$figures"
  local dir base task algo seed
  for dir in "$OUT"/*-s*/; do
    [ -f "$dir/eval.csv" ] || continue
    base=$(basename "$dir")
    seed=${base##*-s}
    base=${base%-s*}
    algo=${base##*-}
    task=${base%-*}
    run_figures "$dir" "$task" "$algo" "$seed" >> "$figures"
  done
  {
    echo "Per run (final = mean success_final of the last three evaluations; any = the same for"
    echo "success at any step; first = first evaluation with success_final >= 0.5):"
    echo
    echo "| task | algo | seed | steps | final | any | first | mean R | final distance | wall | env steps/s |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|"
    sort -k1,1 -k2,2 -k3,3n "$figures" | awk '{
      printf "| %s | %s | %s | %d | %.2f | %.2f | %s | %s | %.2f | %dh%02dm | %d |\n", $1, $2, $3,
        $4, $5, $6, $7, $8, $9, int($10 / 3600), int($10 / 60) % 60, $11 }'
    echo
    echo "Per task and algorithm: mean +- standard error over seeds (n = seeds; R over the"
    echo "hierarchical runs only):"
    echo
    echo "| task | algo | n | steps | success_final | any-step success | mean R | final distance | min final over seeds |"
    echo "|---|---|---|---|---|---|---|---|---|"
    sort -k1,1 -k2,2 "$figures" | awk '
      function flush() {
        if (n == 0) return
        printf "| %s | %s | %d | %d | %s | %s | %s | %s | %.2f |\n", key_t, key_a, n, minstep,
          ms(sf, sf2, n), ms(sa, sa2, n), (rn > 0 ? ms(sr, sr2, rn) : "-"), ms(sd, sd2, n), minf
      }
      function ms(s, s2, k,   m, v) {
        m = s / k; v = k > 1 ? (s2 - k * m * m) / (k - 1) : 0; if (v < 0) v = 0
        return sprintf("%.2f +- %.2f", m, sqrt(v / k))
      }
      {
        if ($1 != key_t || $2 != key_a) {
          flush(); key_t = $1; key_a = $2; n = sf = sf2 = sa = sa2 = sr = sr2 = rn = sd = sd2 = 0
          minf = 2; minstep = $4
        }
        n++; sf += $5; sf2 += $5 * $5; sa += $6; sa2 += $6 * $6; sd += $9; sd2 += $9 * $9
        if ($8 != "-") { sr += $8; sr2 += $8 * $8; rn++ }
        if ($5 < minf) minf = $5
        if ($4 < minstep) minstep = $4
      }
      END { flush() }'
  } > "$table"
  cat "$table"
  echo "(tables written to $table; load now: $(cut -d' ' -f1-3 /proc/loadavg))"
}

mode=${1:-suite}
case "$mode" in
  run)
    [ $# -eq 4 ] || { echo "usage: bench/learning.sh run TASK ALGO SEED" >&2; exit 2; }
    known_task "$2" || { echo "learning.sh: unknown task '$2' (${ALL_TASKS[*]})" >&2; exit 2; }
    run_one "$2" "$3" "$4"
    ;;
  table) tables ;;
  collect)
    for dir in "$OUT"/*-s*/; do
      [ -f "$dir/eval.csv" ] || continue
      dest="bench/results/learning/$(basename "$dir")"
      mkdir -p "$dest"
      cp "$dir/config.txt" "$dir/eval.csv" "$dir/train.csv" "$dest/"
      echo "collected $dest ($(($(wc -l < "$dir/eval.csv") - 1)) evaluations)"
    done
    ;;
  suite)
    shift || true
    tasks=("$@")
    [ ${#tasks[@]} -eq 0 ] && tasks=("${ALL_TASKS[@]}")
    jobs_file=$(mktemp)
    for task in "${tasks[@]}"; do
      known_task "$task" || { echo "learning.sh: unknown task '$task' (${ALL_TASKS[*]})" >&2; exit 2; }
      for seed in $(seeds_of "$task"); do
        for algo in $(algos_of "$task"); do echo "$task $algo $seed" >> "$jobs_file"; done
      done
    done
    status=0
    xargs -P "$JOBS" -L 1 bash "$0" run < "$jobs_file" || status=$?
    rm -f "$jobs_file"
    tables
    exit $status
    ;;
  *)
    # Compatibility: bench/learning.sh TASK... trains seed $SEED of brhpo and sac.
    for task in "$@"; do
      known_task "$task" || { echo "learning.sh: unknown argument '$task' (suite, run, table, or tasks: ${ALL_TASKS[*]})" >&2; exit 2; }
      for algo in brhpo sac; do run_one "$task" "$algo" "$SEED"; done
    done
    tables
    ;;
esac
