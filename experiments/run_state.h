// Where a run of a sweep stands, from its run directory alone (and the exit code a local
// runner recorded beside its log). Reads the run-directory format of agent/brhpo/run_directory.h
// (eval.csv, train.csv, checkpoints/, .lock), never the agent's code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace brhpo::experiments {

enum class RunState {
  kPending,      // no run directory yet
  kRunning,      // some process holds the run's .lock (a brhpo train writing it)
  kDone,         // eval.csv's last step >= the budget (the trainer evaluates at the end)
  kInterrupted,  // short of its budget with a checkpoint: `brhpo train --resume` continues it
  kFailed,       // short of its budget, not running, and its last attempt exited non-zero
  kBroken,       // a run directory without any checkpoint, not running: start it afresh
};
const char* RunStateName(RunState state);

struct RunStatus {
  RunState state = RunState::kPending;
  int64_t step = 0;       // the last env step written (train.csv, else eval.csv); 0 if none
  int64_t eval_step = 0;  // the last evaluation's step; 0 if none
  int exit_code = -1;     // the recorded exit code of the last local attempt; -1 if none
};

// True when a process holds the flock on <dir>/.lock. Probes with flock(LOCK_SH | LOCK_NB) on
// a descriptor of its own, released at once; false when there is no lock file.
bool IsLocked(const std::string& dir);

// The first field of the last complete data row of a CSV file as a whole number; 0 when the
// file is missing or has no data row. Reads only the file's tail.
int64_t LastStepOf(const std::string& csv_path);

// The header and the last complete data row of a CSV file, split at commas; both empty when
// the file is missing, and the row empty when it has no complete data row. Reads the first line
// and the file's tail only.
struct CsvTail {
  std::vector<std::string> header, row;
  // The row's value of column name as a number; NaN when absent or not a number.
  double Get(const std::string& name) const;
};
CsvTail LastRowOf(const std::string& csv_path);

// True when <dir>/checkpoints holds a .ckpt file (what --resume starts from).
bool HasCheckpoint(const std::string& dir);

// The state of the run at dir with this budget. exit_file, when not empty, is where a local
// runner wrote the last attempt's exit code (one number); a missing file means none.
RunStatus ProbeRun(const std::string& dir, int64_t budget, const std::string& exit_file = "");

}  // namespace brhpo::experiments
