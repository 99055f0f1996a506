// `brhpo sweep plan` and `brhpo sweep status` as text: what a sweep will run, and where each
// run stands (its run directory, the local runner's exit code, and squeue when present).
#pragma once

#include <string>
#include <vector>

#include "experiments/run_state.h"
#include "experiments/sweep.h"

namespace brhpo::experiments {

// One line per run: its array index, name, budget and the `brhpo train` command, then the
// total of runs and env steps.
std::string FormatPlan(const Sweep& sweep);

struct SweepStatus {
  std::vector<RunStatus> runs;     // per run of the sweep, in order
  std::vector<std::string> queue;  // per run: squeue's state of its array task, or ""
  bool queue_known = false;        // squeue answered
  std::string queue_note;          // why not, when it did not
  int done = 0, running = 0, failed = 0, interrupted = 0, pending = 0, queued = 0;
};

// Probes every run; asks squeue for the sweep's job array when query_queue and squeue exists.
SweepStatus GetSweepStatus(const Sweep& sweep, bool query_queue);

// The status as a table and a summary line.
std::string FormatStatus(const Sweep& sweep, const SweepStatus& status);

}  // namespace brhpo::experiments
