#!/usr/bin/env bash
# `brhpo sweep` and `brhpo report` end to end on the real executable: plan (and the plan of the
# shipped bench/sweeps/paper.yaml), a bad sweep file,
# a local run in two processes stopped by SIGTERM (the children checkpoint), the status, the
# same command continuing and finishing, a third that skips everything, the Slurm script
# (written, not submitted) and the report of the two seeds.
# Usage: sweep_cli_test.sh BRHPO ROOT
set -u
brhpo=${1:?usage: sweep_cli_test.sh BRHPO ROOT}
root=${2:?usage: sweep_cli_test.sh BRHPO ROOT}
tmp=$(mktemp -d)
runner=""
cleanup() {
  [ -n "$runner" ] && kill -9 "$runner" 2> /dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$tmp"/out/logs/*.log; do [ -f "$f" ] && { echo "---- $f"; tail -n 15 "$f"; }; done
  exit 1
}
cd "$tmp" || exit 1

cat > sweep.yaml << 'YAML'
name: cli
out: out
steps: 2000
seeds: [1, 2]
set: {start_steps: 300, eval_every: 500, eval_episodes: 2, hidden_width: 32, batch_size: 32,
      low_replay: 20000, high_replay: 5000, threads: 1, checkpoint_every: 500}
worlds: [PointMaze]
YAML

# ---- plan
plan=$("$brhpo" sweep plan sweep.yaml 2>&1) || fail "plan exited $?: $plan"
grep -q "PointMaze-brhpo-s2 .*brhpo train --world PointMaze --algo brhpo --seed 2 --steps 2000" \
  <<< "$plan" || fail "plan: $plan"
grep -q "^2 runs, 4000 env steps in all, into out/" <<< "$plan" || fail "plan total: $plan"
# The shipped sweep of the paper's suite plans its 19 runs (5 PointMaze, 6 AntMazeSmall, 2 AntMaze,
# 6 Reacher3D), one line each.
paper=$("$brhpo" sweep plan "$root/bench/sweeps/paper.yaml" 2>&1) ||
  fail "plan of bench/sweeps/paper.yaml exited $?: $paper"
grep -q "^19 runs, 12200000 env steps in all, into runs/paper/" <<< "$paper" ||
  fail "bench/sweeps/paper.yaml plan total: $paper"
[ "$(grep -c " brhpo train --world " <<< "$paper")" = 19 ] ||
  fail "bench/sweeps/paper.yaml: not 19 run lines: $paper"
grep -q "AntMaze-brhpo-s2 .*--steps 2000000 " <<< "$paper" || fail "bench/sweeps/paper.yaml: $paper"
# And the paper's other tasks with the ablations, the k and noise variants and the released
# formulas (issue 12): 27 runs, 32.4M steps, named as bench/learning.sh's paper rows.
rest=$("$brhpo" sweep plan "$root/bench/sweeps/paper-tasks.yaml" 2>&1) ||
  fail "plan of bench/sweeps/paper-tasks.yaml exited $?: $rest"
grep -q "^27 runs, 32400000 env steps in all, into runs/paper-tasks/" <<< "$rest" ||
  fail "bench/sweeps/paper-tasks.yaml plan total: $rest"
grep -q "AntMazeSmall-brhpo-k=10-s1 .*--algo brhpo --seed 1 --steps 1000000 .*--set k=10 " <<< "$rest" ||
  fail "bench/sweeps/paper-tasks.yaml, k = 10: $rest"
grep -q "Reacher3D-released-s2 .*--algo released --seed 2 --steps 200000 " <<< "$rest" ||
  fail "bench/sweeps/paper-tasks.yaml, released: $rest"
grep -q "AntMazeSmall-nobonus-s2 .*--algo nobonus --seed 2 --steps 1000000 " <<< "$rest" ||
  fail "bench/sweeps/paper-tasks.yaml: $rest"

# ---- bad files: located errors, exit 1
printf 'steps: 10\nworlds: [PointMase]\n' > bad.yaml
out=$("$brhpo" sweep plan bad.yaml 2>&1)
[ $? = 1 ] || fail "bad world: exit code"
grep -q "^bad.yaml:2:10: error: worlds\[0\].world: world 'PointMase' does not load" <<< "$out" ||
  fail "bad world message: $out"
printf 'steps: 10\nset: {batch_sise: 3}\nworlds: [PointMaze]\n' > bad2.yaml
out=$("$brhpo" sweep plan bad2.yaml 2>&1)
[ $? = 1 ] || fail "bad key: exit code"
grep -q "^bad2.yaml:2:19: error: batch_sise: unknown config key (did you mean .batch_size.?)" <<< "$out" ||
  fail "bad key message: $out"

# ---- a run whose process fails is reported failed, with its log, and the command exits 1
printf 'out: fout\nsteps: 10\nworlds: [PointMaze]\n' > fail.yaml
out=$("$brhpo" sweep run fail.yaml --binary /bin/false 2>&1)
[ $? = 1 ] || fail "failing run: exit code: $out"
grep -q "failed: see fout/logs/PointMaze-brhpo-s1.log" <<< "$out" || fail "failing run: $out"
grep -q "sweep fail: 0 of 1 runs done, 1 failed" <<< "$out" || fail "failing run: $out"
status=$("$brhpo" sweep status fail.yaml --no-squeue 2>&1)
grep -q "PointMaze-brhpo-s1 *failed (exit 1)" <<< "$status" || fail "failed status: $status"

# ---- run, stopped by SIGTERM once both runs have a checkpoint. Each atomic write pauses 300 ms
# (BRHPO_TEST_SLOW_WRITE_MS, common/atomic_file.h), so that on a fast machine neither run can
# finish between the second one's first checkpoint and the signal.
BRHPO_TEST_SLOW_WRITE_MS=300 "$brhpo" sweep run sweep.yaml --jobs 2 > run1.log 2>&1 &
runner=$!
for _ in $(seq 1 600); do
  n=0
  for s in 1 2; do [ -f "out/PointMaze-brhpo-s$s/checkpoints/latest.ckpt" ] && n=$((n + 1)); done
  [ $n = 2 ] && break
  kill -0 "$runner" 2> /dev/null || break
  sleep 0.2
done
[ $n = 2 ] || fail "both runs never checkpointed: $(cat run1.log)"
kill -TERM "$runner"
wait "$runner"
code=$?
runner=""
[ $code = 143 ] || fail "the stopped runner exited $code, not 143: $(cat run1.log)"
grep -q "stopped by Terminated: 2 run(s) checkpointed, 0 not started" run1.log ||
  fail "stop summary: $(cat run1.log)"
grep -q "\[sweep\] 0/2 done, 2 running, 0 failed, 0 queued" run1.log || fail "progress: $(cat run1.log)"
for s in 1 2; do
  grep -q "interrupted at step" "out/logs/PointMaze-brhpo-s$s.log" ||
    fail "run $s did not checkpoint on the forwarded SIGTERM"
done
status=$("$brhpo" sweep status sweep.yaml --no-squeue 2>&1) || fail "status: $status"
grep -q "2 runs: 0 done, 0 running, 0 failed, 2 interrupted" <<< "$status" || fail "status: $status"

# ---- the same command continues both and finishes
"$brhpo" sweep run sweep.yaml --jobs 2 > run2.log 2>&1 || fail "second run: $(cat run2.log)"
grep -q "sweep cli: 2 of 2 runs done, 0 failed" run2.log || fail "second run: $(cat run2.log)"
grep -q "ETA" run2.log || fail "no ETA: $(cat run2.log)"
for s in 1 2; do
  grep -q "resuming .* at step" "out/logs/PointMaze-brhpo-s$s.log" || fail "run $s did not resume"
  [ "$(tail -n 1 "out/PointMaze-brhpo-s$s/eval.csv" | cut -d, -f1)" = 2000 ] ||
    fail "run $s did not reach its budget"
done
# ---- and a third starts nothing
before=$(cat out/logs/*.log | wc -l)
"$brhpo" sweep run sweep.yaml --jobs 2 > run3.log 2>&1 || fail "third run: $(cat run3.log)"
[ "$(cat out/logs/*.log | wc -l)" = "$before" ] || fail "the third run started a process"
status=$("$brhpo" sweep status sweep.yaml --no-squeue 2>&1)
grep -q "2 runs: 2 done" <<< "$status" || fail "final status: $status"

# ---- the Slurm script, written and checked by bash
out=$("$brhpo" sweep slurm sweep.yaml 2>&1) || fail "sweep slurm: $out"
bash -n out/cli.sbatch || fail "the sbatch script is not valid bash"
grep -q "^#SBATCH --array=0-1$" out/cli.sbatch || fail "array line: $(cat out/cli.sbatch)"

# ---- the report of the two seeds
out=$("$brhpo" report out -o rep 2>&1) || fail "report: $out"
grep -q "| PointMaze | brhpo | 2 | 2 | 2000 |" <<< "$out" || fail "report table: $out"
[ -s rep.md ] || fail "no rep.md"
# The picture, unless this brhpo was built without rendering (then the report says so).
if ! grep -q "no picture: built with BRHPO_WITH_RENDER=OFF" <<< "$out"; then
  [ -s rep.png ] || fail "no rep.png: $out"
fi
# A config.txt written before a key existed groups with one that has the key at the value it
# had then (noise_sigma: the world's): one group of two seeds, as resume and plot read them.
sed -i '/^noise_sigma = /d' out/PointMaze-brhpo-s1/config.txt
grep -q "^noise_sigma = world$" out/PointMaze-brhpo-s2/config.txt || fail "no noise_sigma line"
out=$("$brhpo" report out -o rep2 --no-picture 2>&1) || fail "report: $out"
grep -q "| PointMaze | brhpo | 2 | 2 | 2000 |" <<< "$out" || fail "report across builds: $out"
# Runs of an algorithm group by the keys it reads: two flat SAC runs that differ only in a
# high-level key (high_alpha) form one group, in the report and in plot; a key flat SAC reads
# (low_alpha) still tells them apart.
sed -i 's/^algo = .*/algo = sac/' out/PointMaze-brhpo-s1/config.txt out/PointMaze-brhpo-s2/config.txt
sed -i 's/^high_alpha = .*/high_alpha = 0.05/' out/PointMaze-brhpo-s1/config.txt
out=$("$brhpo" report out -o rep3 --no-picture 2>&1) || fail "report: $out"
grep -q "| PointMaze | sac | 2 | 2 | 2000 |" <<< "$out" || fail "sac runs apart by high_alpha: $out"
if [ -s rep.png ]; then  # a build with rendering
  out=$("$brhpo" plot out/PointMaze-brhpo-s1 out/PointMaze-brhpo-s2 -o plot.png 2>&1) ||
    fail "plot: $out"
  grep -q "(2 runs in 1 groups)" <<< "$out" || fail "plot: sac runs apart by high_alpha: $out"
fi
sed -i 's/^low_alpha = .*/low_alpha = 0.05/' out/PointMaze-brhpo-s1/config.txt
out=$("$brhpo" report out -o rep4 --no-picture 2>&1) || fail "report: $out"
grep -q "| PointMaze | sac low_alpha=0.05 | 1 | 1 | 2000 |" <<< "$out" ||
  fail "sac runs with two low_alpha values in one group: $out"
# ---- report errors name the path and exit 1
out=$("$brhpo" report out/logs 2>&1)
[ $? = 1 ] || fail "report of a folder without runs: exit code: $out"
grep -q "^out/logs: error: neither a run directory (no config.txt) nor a folder of runs" <<< "$out" ||
  fail "report error: $out"
echo "sweep_cli_test: ok"
