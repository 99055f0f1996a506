#!/usr/bin/env bash
# Acceptance of third-party robots: Bullet's KUKA iiwa (kuka_iiwa/model.urdf from
# ../shared/testdata/bullet_data, read in place; a mass-0 root, i.e. a fixed base) trains from a
# reaching world file with `brhpo train --world FILE`: `robot info` reports the base, the world
# checks, and the run directory gets an eval.csv with finite rows. Skipped (exit 77) without the
# data folder.
# Usage: train_third_party_arm_test.sh BRHPO ROOT
set -u
brhpo=${1:?usage: train_third_party_arm_test.sh BRHPO ROOT}
root=${2:?usage: train_third_party_arm_test.sh BRHPO ROOT}
data="$root/../shared/testdata/bullet_data"
if [ ! -d "$data" ]; then
  echo "SKIP: no $data (Bullet's public URDFs are read in place, never copied here)"
  exit 77
fi
data=$(cd "$data" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# shellcheck source=tests/support/csv_checks.sh
. "$(dirname "$0")/../support/csv_checks.sh"

out=$("$brhpo" robot info "$data/kuka_iiwa/model.urdf" 2>&1) || fail "robot info: $out"
grep -q "^  (fixed: the root link 'lbr_iiwa_link_0' has mass 0 (PyBullet's static-base convention))$" \
  <<< "$out" || fail "robot info base: $out"
grep -q "^actuators (7, in action order):$" <<< "$out" || fail "robot info actuators: $out"

world="$tmp/KukaReach.yaml"
cat > "$world" <<YAML
description: KUKA iiwa (Bullet's data folder) reaching a 3-D target with its last link.
kind: arm
robot:
  urdf: $data/kuka_iiwa/model.urdf
  tip: lbr_iiwa_link_7
  effort: 100
goal_dim: 3
contacts: false
train_goals: {sample: normal, mean: [0.4, 0, 0.8], sigma: 0.15}
eval_goals: {draw: 2, seed: 3}
reward: sparse
success_radius: 0.1
episode_steps: 50
control_period: 0.02
physics_substep: 0.005
agent: {k: 5, start_steps: 200, eval_every: 300}
YAML
out=$("$brhpo" world check "$world" 2>&1) || fail "world check: $out"
grep -q ": ok: KukaReach: arm, robot model.urdf, goal_dim 3" <<< "$out" || fail "summary: $out"

run="$tmp/run"
"$brhpo" train --world "$world" --steps 600 --seed 1 --set eval_episodes=2 \
  --set hidden_width=32 --set batch_size=32 --set low_replay=20000 --set high_replay=5000 \
  --set threads=1 --set checkpoint_every=0 --out "$run" > "$tmp/log" 2>&1 ||
  fail "train exited $?: $(cat "$tmp/log")"
for f in config.txt train.csv eval.csv checkpoints/latest.ckpt; do
  [ -s "$run/$f" ] || fail "missing $f: $(ls -R "$run")"
done
[ "$(wc -l < "$run/eval.csv")" = 3 ] || fail "eval.csv rows: $(cat "$run/eval.csv")"
[ "$(cut -d, -f1,2 "$run/eval.csv" | tail -2 | tr '\n' ' ')" = "300,2 600,2 " ] ||
  fail "eval.csv steps: $(cat "$run/eval.csv")"
finite_but_fell "$run/eval.csv" || fail "non-finite eval numbers (or a fell or upright column): $(cat "$run/eval.csv")"
finite_but_fell "$run/train.csv" || fail "non-finite train numbers (or a fell or upright column)"
echo "train_third_party_arm_test: ok"
cat "$run/eval.csv"
