#!/usr/bin/env bash
# `bench/learning.sh status`: each planned run of the suite is reported as done (committed, or
# here and not yet collected), training now (its .lock held), stopped part-way (resumable here
# when its latest checkpoint is, else rerun from 0) or not started, with the counts; a wrong
# argument exits 2. On made-up run directories: nothing trains.
# Usage: learning_status_test.sh ROOT
set -u
root=${1:?usage: learning_status_test.sh ROOT}
tmp=$(mktemp -d)
holder=
cleanup() {
  if [ -n "$holder" ]; then
    pkill -P "$holder" 2> /dev/null
    kill "$holder" 2> /dev/null
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

eval_csv() {  # DIR LAST_STEP: an eval.csv whose last row is at LAST_STEP
  mkdir -p "$1"
  printf 'step,episodes,success_final\n10000,10,0\n%s,10,1\n' "$2" > "$1/eval.csv"
}
eval_csv "$tmp/results/PointMaze-brhpo-s1" 200000  # committed, done
eval_csv "$tmp/results/PointMaze-brhpo-s2" 100000  # committed part-way, no checkpoint here
eval_csv "$tmp/out/PointMaze-brhpo-s3" 50000       # here part-way, resumable
mkdir -p "$tmp/out/PointMaze-brhpo-s3/checkpoints"
touch "$tmp/out/PointMaze-brhpo-s3/checkpoints/latest.ckpt"
eval_csv "$tmp/out/PointMaze-brhpo-s4" 200000  # done here, not collected
eval_csv "$tmp/out/PointMaze-brhpo-s5" 30000   # training now: its lock held
echo 4242 > "$tmp/out/PointMaze-brhpo-s5/.lock"
flock "$tmp/out/PointMaze-brhpo-s5/.lock" sleep 60 > /dev/null 2>&1 &
holder=$!
for _ in $(seq 50); do flock -n "$tmp/out/PointMaze-brhpo-s5/.lock" true || break; sleep 0.1; done

out=$(OUT="$tmp/out" RESULTS="$tmp/results" bash "$root/bench/learning.sh" status suite 2>&1) ||
  fail "status exited $?: $out"
expect() { grep -qF -- "$1" <<< "$out" || fail "no line '$1' in: $out"; }
expect "  PointMaze-brhpo-s1: done (200000 steps, $tmp/results/PointMaze-brhpo-s1)"
expect "  PointMaze-brhpo-s2: stopped (last evaluated at 100000 of 200000), no checkpoint in $tmp/out (reruns from 0 here)"
expect "  PointMaze-brhpo-s3: stopped (last evaluated at 50000 of 200000); resumes here with \`bench/learning.sh run PointMaze brhpo 3\`"
expect "  PointMaze-brhpo-s4: done here, not collected ($tmp/out/PointMaze-brhpo-s4; bench/learning.sh collect)"
expect "  PointMaze-brhpo-s5: training now (pid 4242, last evaluated at 30000 of 200000)"
expect "  AntMaze-brhpo-s2: not started (2000000 steps)"
expect "  Reacher3D-sac-s3: not started (200000 steps)"
# The suite: PointMaze 5, AntMazeSmall 6, AntMaze 2, Reacher3D 6.
[ "$(tail -n 1 <<< "$out")" = "2 done, 3 part-way, 14 not started" ] || fail "counts: $out"
[ "$(grep -c '^  ' <<< "$out")" = 19 ] || fail "runs listed: $out"
grep -q "^paper:" <<< "$out" && fail "status suite listed the paper's rows: $out"

out=$(OUT="$tmp/out" RESULTS="$tmp/results" bash "$root/bench/learning.sh" status both 2>&1)
[ $? = 2 ] || fail "status both: exit code: $out"
grep -q "usage: bench/learning.sh status \[suite|paper\]" <<< "$out" || fail "usage: $out"
echo "learning_status_test: ok"
