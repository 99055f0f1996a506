#include "experiments/sweep_status.h"

#include <cstdio>

#include "experiments/slurm.h"

namespace brhpo::experiments {
namespace {

std::string Pad(const std::string& s, size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

size_t NameWidth(const Sweep& sweep) {
  size_t w = 4;
  for (const PlannedRun& r : sweep.runs) w = std::max(w, r.name.size() + 2);
  return w;
}

}  // namespace

std::string FormatPlan(const Sweep& sweep) {
  std::string out;
  const size_t w = NameWidth(sweep);
  int64_t total = 0;
  out += Pad("#", 5) + Pad("run", w) + Pad("steps", 10) + "command\n";
  for (size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& r = sweep.runs[i];
    std::string cmd = "brhpo";
    for (const std::string& a : r.TrainArgs()) cmd += " " + a;
    out +=
        Pad(std::to_string(i), 5) + Pad(r.name, w) + Pad(std::to_string(r.steps), 10) + cmd + "\n";
    total += r.steps;
  }
  out += std::to_string(sweep.runs.size()) + " runs, " + std::to_string(total) +
         " env steps in all, into " + sweep.out + "/ (logs in " + sweep.LogDir() + "/)\n";
  return out;
}

SweepStatus GetSweepStatus(const Sweep& sweep, bool query_queue) {
  SweepStatus st;
  for (const PlannedRun& r : sweep.runs) {
    st.runs.push_back(ProbeRun(r.dir, r.steps, sweep.LogDir() + "/" + r.name + ".exit"));
  }
  st.queue.assign(sweep.runs.size(), "");
  if (query_queue) {
    const std::vector<QueuedTask> tasks = QueryQueue(sweep.name, &st.queue_known, &st.queue_note);
    for (const QueuedTask& t : tasks) {
      if (t.index >= 0 && static_cast<size_t>(t.index) < st.queue.size()) {
        st.queue[static_cast<size_t>(t.index)] = t.state + " (job " + t.job_id + ")";
      }
    }
  } else {
    st.queue_note = "not asked";
  }
  for (size_t i = 0; i < st.runs.size(); ++i) {
    switch (st.runs[i].state) {
      case RunState::kDone:
        ++st.done;
        break;
      case RunState::kRunning:
        ++st.running;
        break;
      case RunState::kFailed:
        ++st.failed;
        break;
      case RunState::kInterrupted:
        ++st.interrupted;
        break;
      case RunState::kPending:
      case RunState::kBroken:
        ++st.pending;
        break;
    }
    if (!st.queue[i].empty()) ++st.queued;
  }
  return st;
}

std::string FormatStatus(const Sweep& sweep, const SweepStatus& st) {
  std::string out;
  const size_t w = NameWidth(sweep);
  out += Pad("#", 5) + Pad("run", w) + Pad("state", 15) + Pad("step", 22) +
         (st.queue_known ? "slurm" : "") + "\n";
  for (size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& r = sweep.runs[i];
    const RunStatus& s = st.runs[i];
    std::string state = RunStateName(s.state);
    if (s.state == RunState::kFailed) state += " (exit " + std::to_string(s.exit_code) + ")";
    out += Pad(std::to_string(i), 5) + Pad(r.name, w) + Pad(state, 15) +
           Pad(std::to_string(s.step) + "/" + std::to_string(r.steps), 22) + st.queue[i] + "\n";
  }
  char line[256];
  std::snprintf(line, sizeof(line),
                "%zu runs: %d done, %d running, %d failed, %d interrupted, %d not started",
                sweep.runs.size(), st.done, st.running, st.failed, st.interrupted, st.pending);
  out += line;
  if (st.queue_known) {
    out += "; " + std::to_string(st.queued) + " in the Slurm queue (job name " + sweep.name + ")";
  } else {
    out += " (Slurm: " + st.queue_note + ")";
  }
  out += "\n";
  return out;
}

}  // namespace brhpo::experiments
