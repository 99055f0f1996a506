// `brhpo sweep slurm` and the Slurm half of `brhpo sweep status`: a sweep as an sbatch job
// array (one array task per run, in the sweep's order), its submission, and squeue's view.
//
// Each array task runs one cell as a plain `brhpo train` process (exec'd, so it is the batch
// step's own process): `--resume` when the run directory holds a checkpoint, so that a
// requeued or preempted task continues where it stopped, otherwise a fresh run. The script asks
// for `--signal=B:TERM@<signal_seconds>`: the trainer's SIGTERM handler writes its checkpoint
// at the end of the episode, before the time limit's kill. `--requeue` lets Slurm requeue it.
#pragma once

#include <string>
#include <vector>

#include "experiments/sweep.h"

namespace brhpo::experiments {

// The sbatch script. binary is the brhpo executable the tasks run; every path in the script is
// made absolute. Logs go to <out>/logs/slurm-<job>_<task>.log.
std::string SlurmScript(const Sweep& sweep, const std::string& binary);

// <out>/<name>.sbatch
std::string SlurmScriptPath(const Sweep& sweep);

// The absolute path of `program` found on PATH, or "" when it is not there.
std::string FindOnPath(const std::string& program);

// Runs `sbatch --parsable script` and returns the job id. Throws brhpo::Error with sbatch's
// message when there is no sbatch or it fails.
std::string SubmitScript(const std::string& script_path);

// One array task as squeue shows it.
struct QueuedTask {
  std::string job_id;  // the array's job id
  int index = -1;      // the array task id
  std::string state;   // PENDING, RUNNING, COMPLETING, ...
};

// Parses `squeue --noheader --array --format=%i|%T` output: "123_4|RUNNING", and pending
// ranges "123_[5-7,9%2]|PENDING" expanded into one entry per task. Lines it cannot read are
// skipped.
std::vector<QueuedTask> ParseSqueue(const std::string& text);

// squeue's tasks of the job array named job_name (the sweep's name); ok is false (and the
// result empty) when there is no squeue or it fails, with the reason in *why.
std::vector<QueuedTask> QueryQueue(const std::string& job_name, bool* ok, std::string* why);

}  // namespace brhpo::experiments
