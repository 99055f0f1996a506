#!/usr/bin/env bash
# `brhpo sweep slurm` on a real Slurm: starts a single-node cluster on this machine (munged,
# slurmctld and slurmd on localhost, everything generated in a temporary folder: slurm.conf,
# the munge key and socket, state, spool and logs), submits a two-task job array of short
# PointMaze runs, requeues one task in the middle of its run (`scontrol requeue`: Slurm cancels
# it with SIGTERM, the trainer checkpoints, the task runs again and resumes), waits for both,
# and checks that their eval.csv and train.csv equal the same runs done locally by
# `brhpo sweep run` (all columns but the wall-clock ones, wall_s and steps_per_s).
# Skipped (exit 77) with the reason when Slurm or munge is not installed
# (`bash scripts/install-deps.sh --cluster`) or the test is not root (slurmd runs jobs as
# their user). Everything it starts is stopped on exit, however it exits.
# Usage: slurm_cluster_test.sh BRHPO ROOT
set -u
brhpo=${1:?usage: slurm_cluster_test.sh BRHPO ROOT}
root=${2:?usage: slurm_cluster_test.sh BRHPO ROOT}
skip() {
  echo "slurm_cluster_test: SKIPPED: $*"
  exit 77
}
for p in sbatch squeue scontrol scancel slurmctld slurmd munged; do
  command -v "$p" > /dev/null ||
    skip "no $p on PATH (bash scripts/install-deps.sh --cluster installs slurm-wlm and munge)"
done
[ "$(id -u)" = 0 ] || skip "not root: the single-node cluster's slurmd must run as root"
brhpo=$(readlink -f "$brhpo")

tmp=$(mktemp -d /tmp/brhpo_slurm.XXXXXX)
chmod 755 "$tmp"
conf="$tmp/slurm.conf"
job=""

# Stops what this test started and nothing else: the job, the daemons by their pid files, then
# any process still carrying this cluster's SLURM_CONF (slurmstepd, a trainer), by pid.
cleanup() {
  set +e
  if [ -n "$job" ]; then
    SLURM_CONF=$conf scancel "$job" 2> /dev/null
    for _ in $(seq 1 40); do
      [ -z "$(SLURM_CONF=$conf squeue --noheader --jobs="$job" 2> /dev/null)" ] && break
      sleep 1
    done
  fi
  local f pid
  for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/munged.pid"; do
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2> /dev/null
    for _ in $(seq 1 20); do kill -0 "$pid" 2> /dev/null || break; sleep 0.5; done
    kill -9 "$pid" 2> /dev/null
  done
  unset SLURM_CONF
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    [ "$pid" = $$ ] && continue
    if { tr '\0' '\n' < "$d/environ"; } 2> /dev/null | grep -qxF "SLURM_CONF=$conf"; then
      kill -9 "$pid" 2> /dev/null
    fi
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() {
  echo "FAIL: $*"
  for f in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/out/logs/*; do
    [ -f "$f" ] && { echo "---- $f"; tail -n 25 "$f"; }
  done
  exit 1
}

# ---- Ports: two free TCP ports (none listening on them in /proc/net/tcp*).
listening() { awk 'NR > 1 && $4 == "0A" { split($2, a, ":"); print strtonum("0x" a[2]) }' \
  /proc/net/tcp /proc/net/tcp6 2> /dev/null; }
pick_port() {
  local p
  for _ in $(seq 1 50); do
    p=$((20000 + RANDOM % 30000))
    listening | grep -qx "$p" || { echo "$p"; return; }
  done
  echo 0
}
ctld_port=$(pick_port)
slurmd_port=$(pick_port)
[ "$slurmd_port" = "$ctld_port" ] && slurmd_port=$((ctld_port + 1))

# ---- munge: a key and a socket of our own.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
chmod 755 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$tmp/munge/munge.key"
munged --force --socket="$tmp/munge/munge.socket" --key-file="$tmp/munge/munge.key" \
  --log-file="$tmp/munge/munged.log" --pid-file="$tmp/munge/munged.pid" \
  --seed-file="$tmp/munge/munged.seed" || fail "munged did not start: $(cat "$tmp/munge/munged.log")"

# ---- slurm.conf: this machine as the one node.
cpus=$(nproc)
mem=$(awk '/MemTotal/ { print int($2 / 1024 * 0.8) }' /proc/meminfo)
cat > "$conf" << CONF
ClusterName=brhpotest
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
KillWait=60
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=brhpo Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
slurmctld -c -f "$conf" || fail "slurmctld did not start"
slurmd -N localhost -f "$conf" || fail "slurmd did not start"
idle=""
for _ in $(seq 1 60); do
  state=$(sinfo --noheader --format=%T 2> /dev/null)
  [ "$state" = idle ] && { idle=1; break; }
  sleep 1
done
[ -n "$idle" ] || fail "the node did not become idle (sinfo: ${state:-nothing})"
echo "slurm_cluster_test: cluster up (slurmctld port $ctld_port, $cpus CPUs, ${mem} MB)"

# ---- The sweep: two small PointMaze runs (small networks, a checkpoint at every evaluation).
# Task 1 must still be running when it is requeued, between its first checkpoint and its last
# evaluations: $steps steps leave a window of 8 evaluations (several seconds on a fast machine,
# where 3,000 steps took one second in all and the test's 0.5 s polling missed it in CI).
steps=20000
every=2000
sweep="$tmp/sweep.yaml"
cat > "$sweep" << YAML
name: brhpo_slurm_test_$$
out: $tmp/out
steps: $steps
seeds: [1, 2]
set: {start_steps: 300, eval_every: $every, eval_episodes: 2, hidden_width: 32, batch_size: 32,
      low_replay: 20000, high_replay: 5000, threads: 1, checkpoint_every: $every}
worlds: [PointMaze]
slurm: {cpus_per_task: 1, signal_seconds: 60}
YAML
out=$("$brhpo" sweep slurm "$sweep" --submit 2>&1) || fail "sweep slurm --submit: $out"
echo "$out"
job=$(sed -n 's/^submitted job \([0-9]*\).*/\1/p' <<< "$out")
[ -n "$job" ] || fail "no job id in: $out"
script="$tmp/out/brhpo_slurm_test_$$.sbatch"
grep -q -- "--signal=B:TERM@60" "$script" || fail "no --signal in $script"

# True when squeue answers and no longer lists the job (done, failed or cancelled: it left the
# queue); false while it is listed, and when squeue itself fails for another reason.
job_gone() {
  local out rc
  out=$(squeue --noheader --jobs="$job" 2>&1)
  rc=$?
  if [ $rc = 0 ]; then [ -z "$out" ]; else grep -q "Invalid job id" <<< "$out"; fi
}

# ---- Requeue task 1 in the middle of its run: after its first checkpoint, before its end.
run1="$tmp/out/PointMaze-brhpo-s2"
requeued=""
for _ in $(seq 1 3000); do
  job_gone && fail "job $job left the queue before task 1 reached the middle of its run" \
    "(last evaluation: ${last:-none})"
  last=$(tail -n 1 "$run1/eval.csv" 2> /dev/null | cut -d, -f1)
  if [ -f "$run1/checkpoints/latest.ckpt" ] && [ "$last" -ge "$every" ] 2> /dev/null &&
    [ "$last" -lt $((steps - every)) ]; then
    scontrol requeue "${job}_1" || fail "scontrol requeue ${job}_1"
    requeued=$last
    break
  fi
  sleep 0.1
done
[ -n "$requeued" ] || fail "task 1 never reached the middle of its run"
echo "slurm_cluster_test: requeued task 1 at evaluation step $requeued"
status=$("$brhpo" sweep status "$sweep" 2>&1)
echo "$status"
grep -q "in the Slurm queue" <<< "$status" || fail "sweep status did not read squeue: $status"
# A requeued job waits for a begin time; let it start again now.
for _ in $(seq 1 60); do
  job_gone && fail "job $job left the queue after task 1 was requeued, before it ran again"
  st=$(squeue --noheader --array --jobs="$job" --format='%i|%T' | grep "^${job}_1|")
  [ "$st" = "${job}_1|PENDING" ] && { scontrol update jobid="${job}_1" StartTime=now; break; }
  sleep 0.5
done

# ---- Both tasks finish.
done_both=""
for _ in $(seq 1 480); do
  if job_gone; then
    done_both=1
    break
  fi
  sleep 1
done
[ -n "$done_both" ] || fail "the job array did not finish within 8 minutes"
status=$("$brhpo" sweep status "$sweep" 2>&1)
echo "$status"
grep -q "2 runs: 2 done" <<< "$status" || fail "job $job left the queue, but not both runs are done: $status"
log1=$(ls "$tmp"/out/logs/slurm-"${job}"_1.log)
grep -q "restart 1" "$log1" || fail "task 1 did not run a second time: $(cat "$log1")"
grep -q "interrupted at step" "$log1" || fail "task 1 was not interrupted with a checkpoint"
grep -q "resuming .* at step" "$log1" || fail "task 1 did not resume: $(cat "$log1")"

# ---- The same cells run locally, uninterrupted: the same files but for the clocks.
local_out=$("$brhpo" sweep run "$sweep" --out "$tmp/local" --jobs 2 2>&1) ||
  fail "local sweep run: $local_out"
strip() {  # a CSV without its wall_s and steps_per_s columns
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) drop[i] = ($i == "wall_s" || $i == "steps_per_s") }
    { line = ""; for (i = 1; i <= NF; ++i) if (!drop[i]) line = line $i ","; print line }' "$1"
}
for run in PointMaze-brhpo-s1 PointMaze-brhpo-s2; do
  for f in eval.csv train.csv; do
    [ -s "$tmp/out/$run/$f" ] || fail "no $run/$f from Slurm"
    diff <(strip "$tmp/out/$run/$f") <(strip "$tmp/local/$run/$f") > "$tmp/diff" ||
      fail "$run/$f differs between Slurm and the local run: $(head -n 20 "$tmp/diff")"
  done
done
[ "$(tail -n 1 "$tmp/out/PointMaze-brhpo-s2/eval.csv" | cut -d, -f1)" = "$steps" ] ||
  fail "run 2 did not reach $steps steps"
echo "slurm_cluster_test: ok (job $job: both tasks done, task 1 requeued at step $requeued and" \
  "resumed; eval.csv and train.csv equal the local runs)"
