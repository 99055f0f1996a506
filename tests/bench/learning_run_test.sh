#!/usr/bin/env bash
# `bench/learning.sh run TASK ALGO SEED` with settings in ALGO (ALGO[-key=value...], the names a
# sweep's grid gives its run directories): brhpo-k=10 trains `--algo brhpo --set k=10` into
# TASK-brhpo-k=10-sSEED; a value may hold '-'; EXTRA's words follow; a finished run is skipped;
# a part that is not key=value exits 2 before anything trains. BRHPO is a stand-in script that
# writes down its arguments and an eval.csv, so nothing trains.
# Usage: learning_run_test.sh ROOT
set -u
root=${1:?usage: learning_run_test.sh ROOT}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cat > "$tmp/brhpo" <<'FAKE'
#!/usr/bin/env bash
# Stand-in for brhpo train: its arguments to $ARGS_LOG, a finished eval.csv in --out.
echo "$*" >> "$ARGS_LOG"
out= steps=
while [ $# -gt 0 ]; do
  case "$1" in --out) out=$2; shift ;; --steps) steps=$2; shift ;; esac
  shift
done
mkdir -p "$out"
printf 'step,episodes,success_final\n%s,10,1\n' "$steps" > "$out/eval.csv"
echo "eval step $steps: success_final 1.00"
FAKE
chmod +x "$tmp/brhpo"
export ARGS_LOG="$tmp/args" BRHPO="$tmp/brhpo" OUT="$tmp/out"
learning() { bash "$root/bench/learning.sh" "$@" 2>&1; }

out=$(learning run AntMazeSmall brhpo-k=10 1) || fail "run brhpo-k=10 exited $?: $out"
args=$(tail -n 1 "$ARGS_LOG")
grep -qF -- "train --world AntMazeSmall --algo brhpo --seed 1 --steps 1000000 " <<< "$args" ||
  fail "brhpo-k=10: $args"
grep -qF -- "--set k=10 --out $tmp/out/AntMazeSmall-brhpo-k=10-s1" <<< "$args" ||
  fail "brhpo-k=10's setting or directory: $args"
[ -f "$tmp/out/AntMazeSmall-brhpo-k=10-s1/eval.csv" ] || fail "no run directory: $(ls "$tmp/out")"

# Two settings, one value with a '-', and EXTRA after them.
out=$(EXTRA="tau=0.01" learning run Reacher3D brhpo-high_target_entropy=-0.5-k=5 2) ||
  fail "run with two settings exited $?: $out"
args=$(tail -n 1 "$ARGS_LOG")
grep -qF -- "--algo brhpo --seed 2 --steps 200000 " <<< "$args" || fail "two settings: $args"
grep -qF -- "--set high_target_entropy=-0.5 --set k=5 --set tau=0.01 --out $tmp/out/Reacher3D-brhpo-high_target_entropy=-0.5-k=5-s2" <<< "$args" ||
  fail "two settings' --set words: $args"

# A plain algorithm has no settings; a finished run is not trained again.
out=$(learning run Reacher3D released 1) || fail "run released exited $?: $out"
grep -qF -- "--algo released --seed 1 --steps 200000 --set threads=1 --set eval_every=10000 --set checkpoint_every=10000 --out" <<< "$(tail -n 1 "$ARGS_LOG")" ||
  fail "released: $(tail -n 1 "$ARGS_LOG")"
n=$(wc -l < "$ARGS_LOG")
out=$(learning run AntMazeSmall brhpo-k=10 1) || fail "rerun exited $?: $out"
grep -qF "== AntMazeSmall brhpo-k=10 s1: done" <<< "$out" || fail "rerun of a finished run: $out"
[ "$(wc -l < "$ARGS_LOG")" = "$n" ] || fail "a finished run was trained again"

# A part that is not key=value: exit 2, a message naming it, nothing trained.
out=$(learning run AntMazeSmall brhpo-k10 1)
[ $? = 2 ] || fail "brhpo-k10: exit code: $out"
grep -qF "learning.sh: 'brhpo-k10': 'k10' is not key=value" <<< "$out" || fail "brhpo-k10 message: $out"
[ "$(wc -l < "$ARGS_LOG")" = "$n" ] || fail "brhpo-k10 trained"
[ -e "$tmp/out/AntMazeSmall-brhpo-k10-s1" ] && fail "brhpo-k10 made a run directory"

# The paper's plan lists these rows.
out=$(RESULTS="$tmp/none" learning status paper) || fail "status paper exited $?: $out"
for name in AntMazeSmall-brhpo-k=50-s1 AntMazeSmall-brhpo-noise_sigma=0.05-s1 AntMazeSmall-released-s2 Reacher3D-released-s2; do
  grep -qF "  $name: not started" <<< "$out" || fail "status paper: no $name: $out"
done
grep -qF "  AntMazeSmall-brhpo-k=10-s1: done here, not collected" <<< "$out" || fail "status paper, k=10: $out"
grep -qF "  Reacher3D-released-s1: done here, not collected" <<< "$out" || fail "status paper, released: $out"
# 27 rows: AntPush 4, AntFall 2, AntBigMaze 1, HumanoidMaze 1, Pusher 4, AntMazeSmall 8 + 5, Reacher3D 2.
[ "$(tail -n 1 <<< "$out")" = "2 done, 0 part-way, 25 not started" ] || fail "status paper counts: $out"
echo "learning_run_test: ok"
