#!/usr/bin/env bash
# Learning evidence: trains BrHPO and flat SAC with fixed budgets and seeds, resumes what an
# earlier sitting left unfinished, and prints tables computed from each run's eval.csv and
# train.csv. A benchmark, not a test.
#
#   bench/learning.sh suite [TASK...]       # the suite below (all tasks, or the ones named)
#   bench/learning.sh paper [TASK...]       # the paper's other tasks and the ablations (below)
#   bench/learning.sh run TASK ALGO SEED    # one run of either; ALGO may carry settings,
#                                           #   brhpo-k=10 = --algo brhpo --set k=10 (the
#                                           #   run directory TASK-brhpo-k=10-sSEED, as a
#                                           #   sweep's grid names it)
#   bench/learning.sh table                 # only the tables, from the runs already there
#   bench/learning.sh status [suite|paper]  # each planned run: done, training now, stopped
#                                           #   part-way (resumable here or not), not started
#   bench/learning.sh collect               # copy every run's small files (config.txt,
#                                           #   eval.csv, train.csv) to bench/results/learning/
#   bench/learning.sh readme [--check]      # rewrite (or only compare) the results block of
#                                           #   bench/README.md from `brhpo report`
#   bench/learning.sh TASK...               # compatibility: seed $SEED of brhpo and sac
#
# The suite (the learning targets of bench/README.md; success = success_final, the paper's measure):
#   PointMaze     200k   brhpo seeds 1-5
#   AntMazeSmall  1M     brhpo and sac, seeds 1-3
#   AntMaze       2M     brhpo, seeds 1-2
#   Reacher3D     200k   brhpo and sac, seeds 1-3
# The paper's other tasks and its ablations (issue 12; `paper`):
#   AntPush       2M     brhpo and sac, seeds 1-2
#   AntFall       2M     brhpo, seeds 1-2
#   AntBigMaze    3M     brhpo, seed 1
#   HumanoidMaze  2M     brhpo, seed 1
#   Pusher        500k   brhpo and sac, seeds 1-2
#   AntMazeSmall  1M     noreg, nobonus and vanilla, seeds 1-2 (brhpo's seeds are the suite's)
#   AntMazeSmall  1M     brhpo with k = 10 and 50 (k = 20 is the suite's), seed 1
#   AntMazeSmall  1M     brhpo with noise_sigma = 0.01, 0.05 and 0.1 (the stochastic variants), seed 1
#   AntMazeSmall  1M     released (the released code's formulas), seeds 1-2
#   Reacher3D     200k   released, seeds 1-2
# A 2-core machine does this over several sittings: every run checkpoints (checkpoint_every
# below) and a run directory with a checkpoint short of its budget is continued with
# `brhpo train --resume`; a finished one is skipped.
#
# Environment: BRHPO (binary, default build/app/brhpo), OUT (default runs/learning), RESULTS
# (where `collect` copies to and `status` looks for committed runs, default
# bench/results/learning), JOBS
# (runs at once, default 2), THREADS (update threads per run, default 1), SEED (for the
# compatibility form, default 1), EXTRA (more `--set k=v` words for every new run, e.g. a
# trial setting), and STEPS_<task> to change a budget.
#
# Tables (`brhpo report $OUT`, written to $OUT/table.md with a picture, $OUT/table.png):
#   per run: final = mean success_final of the last three evaluations (any-step success
#     beside it), first = first evaluation step with success_final >= 0.5, mean R and final
#     distance of the last three evaluations, wall time and env steps/s;
#   per task and algorithm: over the seeds, mean +- standard error, median and the IQM with a
#     95 % stratified-bootstrap interval; the probability of improvement between algorithms.
# The same suite as a sweep file: bench/sweeps/paper.yaml (`brhpo sweep run|slurm`).
set -euo pipefail
cd "$(dirname "$0")/.."

BRHPO=${BRHPO:-build/app/brhpo}
OUT=${OUT:-runs/learning}
RESULTS=${RESULTS:-bench/results/learning}
JOBS=${JOBS:-2}
THREADS=${THREADS:-1}
SEED=${SEED:-1}
EXTRA=${EXTRA:-}
STEPS_PointMaze=${STEPS_PointMaze:-200000}
STEPS_AntMazeSmall=${STEPS_AntMazeSmall:-1000000}
STEPS_AntMaze=${STEPS_AntMaze:-2000000}
STEPS_Reacher3D=${STEPS_Reacher3D:-200000}
STEPS_AntPush=${STEPS_AntPush:-2000000}
STEPS_AntFall=${STEPS_AntFall:-2000000}
STEPS_AntBigMaze=${STEPS_AntBigMaze:-3000000}
STEPS_HumanoidMaze=${STEPS_HumanoidMaze:-2000000}
STEPS_Pusher=${STEPS_Pusher:-500000}
EVAL_PointMaze=10000
EVAL_AntMazeSmall=25000
EVAL_AntMaze=50000
EVAL_Reacher3D=10000
EVAL_AntPush=50000
EVAL_AntFall=50000
EVAL_AntBigMaze=50000
EVAL_HumanoidMaze=50000
EVAL_Pusher=25000
CKPT_PointMaze=10000
CKPT_AntMazeSmall=25000
CKPT_AntMaze=50000
CKPT_Reacher3D=10000
CKPT_AntPush=50000
CKPT_AntFall=50000
CKPT_AntBigMaze=50000
CKPT_HumanoidMaze=50000
CKPT_Pusher=25000
SUITE_TASKS=(PointMaze AntMazeSmall AntMaze Reacher3D)
PAPER_TASKS=(AntPush AntFall AntBigMaze HumanoidMaze Pusher AntMazeSmall Reacher3D)
ALL_TASKS=(PointMaze AntMazeSmall AntMaze Reacher3D AntPush AntFall AntBigMaze HumanoidMaze Pusher)

var() { local v="$1_$2"; echo "${!v}"; }
# The suite's seeds and algorithms of a task, and the paper rows' ($2 = paper).
seeds_of() {
  if [ "${2:-}" = paper ]; then
    case "$1" in AntBigMaze | HumanoidMaze) echo 1 ;; *) echo 1 2 ;; esac
  else
    case "$1" in PointMaze) echo 1 2 3 4 5 ;; AntMaze) echo 1 2 ;; *) echo 1 2 3 ;; esac
  fi
}
algos_of() {
  if [ "${2:-}" = paper ]; then
    case "$1" in
      AntPush | Pusher) echo brhpo sac ;;
      AntMazeSmall) echo noreg nobonus vanilla released ;;
      Reacher3D) echo released ;;
      *) echo brhpo ;;
    esac
  else
    case "$1" in PointMaze | AntMaze) echo brhpo ;; *) echo brhpo sac ;; esac
  fi
}
# The paper rows run once (seed 1): AntMazeSmall's k and noise variants.
variants_of() {
  [ "${2:-}" = paper ] && [ "$1" = AntMazeSmall ] &&
    echo brhpo-k=10 brhpo-k=50 brhpo-noise_sigma=0.01 brhpo-noise_sigma=0.05 brhpo-noise_sigma=0.1
  return 0
}
# Every planned run of a task as "TASK ALGO SEED" lines: seed by seed the algorithms, then the
# one-seed variants.
plan_of() {
  local task=$1 mode=$2 seed algo
  for seed in $(seeds_of "$task" "$mode"); do
    for algo in $(algos_of "$task" "$mode"); do echo "$task $algo $seed"; done
  done
  for algo in $(variants_of "$task" "$mode"); do echo "$task $algo 1"; done
}
in_list() { local t=$1 x; shift; for x in "$@"; do [ "$x" = "$t" ] && return 0; done; return 1; }
known_task() { in_list "$1" "${ALL_TASKS[@]}"; }

# The step of a run's last evaluation; nothing before its first (eval.csv holds only its header).
last_step() { awk -F, 'NR > 1 { s = $1 } END { if (s != "") print s }' "$1/eval.csv" 2> /dev/null; }

# ALGO[-key=value...] of a run's name: the algorithm, then its settings one a line (a value may
# hold '-': high_target_entropy=-0.5).
algo_part() { echo "${1%%-*}"; }
settings_part() {
  [[ $1 == *-* ]] || return 0
  sed -E 's/-([A-Za-z_][A-Za-z0-9_]*=)/\n\1/g' <<< "${1#*-}"
}

# One run: fresh, resumed, or skipped when done.
run_one() {
  local task=$1 algo=$2 seed=$3
  local dir="$OUT/$task-$algo-s$seed" steps kv settings=()
  steps=$(var STEPS "$task")
  while IFS= read -r kv; do
    [ -z "$kv" ] && continue
    [[ $kv == [A-Za-z_]*=?* ]] || {
      echo "learning.sh: '$algo': '$kv' is not key=value (ALGO[-key=value...], e.g. brhpo-k=10)" >&2
      return 2
    }
    settings+=("$kv")
  done <<< "$(settings_part "$algo")"
  mkdir -p "$OUT"
  if [ -f "$dir/eval.csv" ] && [ "$(last_step "$dir")" -ge "$steps" ] 2> /dev/null; then
    echo "== $task $algo s$seed: done ($dir)"
    return 0
  fi
  if [ -f "$dir/checkpoints/latest.ckpt" ]; then
    # The checkpoint may be older than the last evaluation (a run killed between the two):
    # brhpo train says where it resumes, and drops the rows after that step.
    echo "== $task $algo s$seed: resuming from its latest checkpoint (last evaluated at step" \
      "$(last_step "$dir" | grep . || echo "none yet")) -> $steps ($dir)"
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
    for w in "${settings[@]}"; do sets+=(--set "$w"); done
    for w in $EXTRA; do sets+=(--set "$w"); done
    "$BRHPO" train --world "$task" --algo "$(algo_part "$algo")" --seed "$seed" --steps "$steps" \
      "${sets[@]}" --out "$dir" > "$dir.log" 2>&1 || {
      echo "== $task $algo s$seed: FAILED (see $dir.log)"
      return 1
    }
  fi
  echo "== $task $algo s$seed: $(grep '^eval' "$dir.log" | tail -n 1)"
}

# Where every planned run stands, from its eval.csv here ($OUT) and the committed one
# ($RESULTS): done; training now (its .lock held); stopped part-way, resumable here when $OUT
# holds its latest checkpoint (else a new machine reruns it from 0); or not started. Ends with
# the counts.
status() {
  local which=${1:-all} m task seed algo name steps here kept done=0 partial=0 todo=0
  local modes=(suite paper) tasks
  case "$which" in suite | paper) modes=("$which") ;; all) ;; *)
    echo "usage: bench/learning.sh status [suite|paper]" >&2
    return 2
    ;;
  esac
  for m in "${modes[@]}"; do
    echo "$m:"
    if [ "$m" = paper ]; then tasks=("${PAPER_TASKS[@]}"); else tasks=("${SUITE_TASKS[@]}"); fi
    for task in "${tasks[@]}"; do
      steps=$(var STEPS "$task")
      while read -r task algo seed <&3; do
        name="$task-$algo-s$seed"
        here=$(last_step "$OUT/$name" || true)
        kept=$(last_step "$RESULTS/$name" || true)
        if [ -e "$OUT/$name/.lock" ] && ! flock -n "$OUT/$name/.lock" true; then
          echo "  $name: training now (pid $(head -c 16 "$OUT/$name/.lock" | tr -d '\n')," \
            "last evaluated at ${here:-0} of $steps)"
          partial=$((partial + 1))
        elif [ -n "$kept" ] && [ "$kept" -ge "$steps" ]; then
          echo "  $name: done ($steps steps, $RESULTS/$name)"
          done=$((done + 1))
        elif [ -n "$here" ] && [ "$here" -ge "$steps" ]; then
          echo "  $name: done here, not collected ($OUT/$name; bench/learning.sh collect)"
          done=$((done + 1))
        elif [ -f "$OUT/$name/checkpoints/latest.ckpt" ]; then
          echo "  $name: stopped (last evaluated at ${here:-0} of $steps); resumes here with" \
            "\`bench/learning.sh run $task $algo $seed\`"
          partial=$((partial + 1))
        elif [ -n "$kept" ] || [ -n "$here" ]; then
          echo "  $name: stopped (last evaluated at ${kept:-$here} of $steps), no checkpoint in $OUT (reruns" \
            "from 0 here)"
          partial=$((partial + 1))
        else
          echo "  $name: not started ($steps steps)"
          todo=$((todo + 1))
        fi
      done 3< <(plan_of "$task" "$m")
    done
  done
  echo "$done done, $partial part-way, $todo not started"
}

# The tables: `brhpo report` over the run directories (experiments/README.md).
tables() {
  "$BRHPO" report "$OUT" -o "$OUT/table"
  echo "(tables written to $OUT/table.md and $OUT/table.png; load now: $(cut -d' ' -f1-3 /proc/loadavg))"
}

# The results block of bench/README.md: the lines between `<!-- report:begin DIR -->` and
# `<!-- report:end -->` are the Markdown of `brhpo report DIR --no-picture` (its defaults:
# 2000 bootstrap replicates, seed 0). `readme` rewrites them; `readme --check` only compares and
# exits 1, with the difference, when they differ (the lint test tests/bench/ runs it). README
# (default bench/README.md) names another file.
readme() {
  local check=${1:-} file=${README:-bench/README.md}
  local begin end dir
  begin=$(grep -n '^<!-- report:begin .* -->$' "$file" | cut -d: -f1 || true)
  end=$(grep -n '^<!-- report:end -->$' "$file" | cut -d: -f1 || true)
  if [ "$(wc -w <<< "$begin")" != 1 ] || [ "$(wc -w <<< "$end")" != 1 ] || [ "$end" -le "$begin" ]; then
    echo "learning.sh: $file needs one '<!-- report:begin DIR -->' line and one '<!-- report:end -->' line after it" >&2
    return 1
  fi
  dir=$(sed -n "${begin}s/^<!-- report:begin \(.*\) -->\$/\1/p" "$file")
  local work
  work=$(mktemp -d)
  "$BRHPO" report "$dir" -o "$work/report" --no-picture > "$work/log" 2>&1 || {
    echo "learning.sh: brhpo report $dir failed: $(cat "$work/log")" >&2
    rm -rf "$work"
    return 1
  }
  { head -n "$begin" "$file"; cat "$work/report.md"; tail -n "+$end" "$file"; } > "$work/readme"
  if [ "$check" = --check ]; then
    if ! diff -u "$file" "$work/readme" > "$work/diff"; then
      echo "$file: the results block (lines $((begin + 1))-$((end - 1))) differs from \`brhpo report $dir --no-picture\`; run \`bench/learning.sh readme\` to regenerate it:" >&2
      cat "$work/diff" >&2
      rm -rf "$work"
      return 1
    fi
    echo "$file: the results block is \`brhpo report $dir\`'s output"
  else
    cp "$work/readme" "$file"
    echo "rewrote the results block of $file from \`brhpo report $dir\`"
  fi
  rm -rf "$work"
}

mode=${1:-suite}
case "$mode" in
  run)
    [ $# -eq 4 ] || { echo "usage: bench/learning.sh run TASK ALGO SEED" >&2; exit 2; }
    known_task "$2" || { echo "learning.sh: unknown task '$2' (${ALL_TASKS[*]})" >&2; exit 2; }
    run_one "$2" "$3" "$4"
    ;;
  table) tables ;;
  status)
    [ $# -le 2 ] || { echo "usage: bench/learning.sh status [suite|paper]" >&2; exit 2; }
    status "${2:-all}"
    ;;
  readme)
    [ $# -le 2 ] && { [ $# -lt 2 ] || [ "$2" = --check ]; } ||
      { echo "usage: bench/learning.sh readme [--check]" >&2; exit 2; }
    readme "${2:-}"
    ;;
  collect)
    for dir in "$OUT"/*-s*/; do
      [ -f "$dir/eval.csv" ] || continue
      # A run stopped before its first evaluation has nothing to report yet.
      [ -n "$(last_step "$dir")" ] || { echo "skipped $dir (no evaluation yet)"; continue; }
      dest="$RESULTS/$(basename "$dir")"
      mkdir -p "$dest"
      cp "$dir/config.txt" "$dir/eval.csv" "$dir/train.csv" "$dest/"
      echo "collected $dest ($(($(wc -l < "$dir/eval.csv") - 1)) evaluations)"
    done
    ;;
  suite | paper)
    shift || true
    tasks=("$@")
    if [ "$mode" = paper ]; then known=("${PAPER_TASKS[@]}"); else known=("${SUITE_TASKS[@]}"); fi
    [ ${#tasks[@]} -eq 0 ] && tasks=("${known[@]}")
    jobs_file=$(mktemp)
    for task in "${tasks[@]}"; do
      in_list "$task" "${known[@]}" || { echo "learning.sh: '$task' is not one of $mode's tasks (${known[*]})" >&2; exit 2; }
      plan_of "$task" "$mode" >> "$jobs_file"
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
      known_task "$task" || { echo "learning.sh: unknown argument '$task' (suite, paper, run, table, status, collect, readme, or tasks: ${SUITE_TASKS[*]})" >&2; exit 2; }
      for algo in brhpo sac; do run_one "$task" "$algo" "$SEED"; done
    done
    tables
    ;;
esac
