#!/usr/bin/env bash
# Acceptance of the world format: a maze written by hand from worlds/README.md
# (tests/worlds/hand_written_maze.yaml, a layout of its own, the default robot) passes
# `brhpo world check` and trains with `brhpo train --world FILE`, no code changes: the run
# directory gets an eval.csv with rows, evaluated on the file's own goals.
# Usage: train_hand_maze_test.sh BRHPO ROOT
set -u
brhpo=${1:?usage: train_hand_maze_test.sh BRHPO ROOT}
root=${2:?usage: train_hand_maze_test.sh BRHPO ROOT}
world="$root/tests/worlds/hand_written_maze.yaml"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# shellcheck source=tests/support/csv_checks.sh
. "$(dirname "$0")/../support/csv_checks.sh"

out=$("$brhpo" world check "$world" 2>&1) || fail "world check: $out"
grep -q ": ok: HandS: maze 7x7 cells of 4 m, robot ant.urdf, goal_dim 2, 2 eval goals" <<< "$out" ||
  fail "world check summary: $out"

# Small networks so the smoke test is quick; the schedule (k, start_steps, eval_every) is the
# world file's own `agent:` block.
run="$tmp/run"
"$brhpo" train --world "$world" --steps 800 --seed 2 --set eval_episodes=2 \
  --set hidden_width=32 --set batch_size=32 --set low_replay=20000 --set high_replay=5000 \
  --set threads=1 --set checkpoint_every=0 --out "$run" > "$tmp/log" 2>&1 ||
  fail "train exited $?: $(cat "$tmp/log")"

for f in config.txt train.csv eval.csv checkpoints/latest.ckpt; do
  [ -s "$run/$f" ] || fail "missing $f: $(ls -R "$run")"
done
# The world's agent block reached the trainer, over AntMaze's defaults (a world of one's own),
# and the run said so.
grep -q "^note: hand_written_maze is not a shipped world: its settings start from AntMaze's defaults" \
  "$tmp/log" || fail "no note on the defaults: $(cat "$tmp/log")"
for kv in "k = 10" "start_steps = 200" "eval_every = 400" "world = $world" "normalize_obs = true"; do
  grep -qx "$kv" "$run/config.txt" || fail "config.txt lacks '$kv': $(cat "$run/config.txt")"
done
# eval.csv: the header and one row per evaluation (steps 400 and 800), finite numbers.
[ "$(wc -l < "$run/eval.csv")" = 3 ] || fail "eval.csv rows: $(cat "$run/eval.csv")"
head -1 "$run/eval.csv" | grep -q "^step,episodes,success_final,success,final_distance," ||
  fail "eval.csv header: $(head -1 "$run/eval.csv")"
[ "$(cut -d, -f1,2 "$run/eval.csv" | tail -2 | tr '\n' ' ')" = "400,2 800,2 " ] ||
  fail "eval.csv steps: $(cat "$run/eval.csv")"
finite_but_fell "$run/eval.csv" || fail "non-finite eval numbers (or a fell or upright column): $(cat "$run/eval.csv")"
# The evaluation episodes ran on the hand-written world's goals, in the file's order (G, A).
for ep in 0 1; do
  [ -s "$run/trajectories/step_000000800_ep$ep.json" ] || fail "no trajectory of episode $ep"
done
grep -q '"task":"HandS"' "$run/trajectories/step_000000800_ep0.json" || fail "task name"
grep -q '"desired_goal":\[16.0,16.0\]' "$run/trajectories/step_000000800_ep0.json" ||
  fail "episode 0 goal is not G (16, 16)"
grep -q '"desired_goal":\[0.0,8.0\]' "$run/trajectories/step_000000800_ep1.json" ||
  fail "episode 1 goal is not A (0, 8)"
echo "train_hand_maze_test: ok"
