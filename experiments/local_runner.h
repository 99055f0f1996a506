// `brhpo sweep run`: the runs of a sweep on this machine, N at a time, each a plain
// `brhpo train` (or `brhpo train --resume`) child process.
//
// Before starting, each run is probed (experiments/run_state.h): a done run is skipped, one
// that another process is writing is left to it, an interrupted one (a checkpoint short of its
// budget) is resumed, and one without a checkpoint is started afresh (its directory removed
// first). A child's stdout and stderr go to <out>/logs/<name>.log (appended) and its exit code to
// <out>/logs/<name>.exit: the run directory itself is brhpo train's to create.
//
// SIGINT and SIGTERM are forwarded to the children, which checkpoint at the end of their
// episode and exit; no new run is started, and the runner waits for every child. Children
// run in process groups of their own, so a terminal's Ctrl-C reaches them once, through the
// runner.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "experiments/sweep.h"

namespace brhpo::experiments {

struct LocalRunOptions {
  int jobs = 1;                  // runs at once
  std::string binary;            // the brhpo executable the children run
  double progress_seconds = 10;  // between summary lines (also printed on every change)
  bool rewrite_line = false;     // a terminal: rewrite one summary line instead
  std::FILE* out = stdout;       // where the summary goes
};

struct LocalRunSummary {
  int done = 0;            // runs at their budget when the runner stopped (skipped included)
  int failed = 0;          // runs whose child exited non-zero
  int busy_elsewhere = 0;  // runs another process was writing (left alone)
  int not_started = 0;     // runs not started because the runner was stopped
  int interrupted = 0;     // runs stopped by a forwarded signal (checkpointed)
  int signal = 0;          // the signal that stopped the runner; 0 if none
  std::vector<std::string> failed_logs;  // the log of each failed run
};

// Runs every run of the sweep that is not done. Throws brhpo::Error when jobs < 1, the binary
// is not executable, or the log folder cannot be made.
LocalRunSummary RunSweepLocally(const Sweep& sweep, const LocalRunOptions& options);

}  // namespace brhpo::experiments
