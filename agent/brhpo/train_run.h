// One training run from the command line's request to a finished (or interrupted) run
// directory, what `brhpo train` does: the configuration resolved for a new run (ResolveConfig)
// or read back from the run being resumed, the environments, the Trainer, the run directory
// held by this process (RunLock), resuming from its newest intact checkpoint
// (FindResumePoint), and the training loop (TrainInRunDirectory) with SIGINT/SIGTERM as a
// request to stop at the next episode end (common/stop_signal.h). Meanwhile stdout gets the run
// directory, each evaluation and how the run ended (with the command that resumes it), and
// stderr a progress line (common/progress.h: rewritten on a terminal, "[train] " lines every
// 10 s otherwise).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/run_directory.h"
#include "sim/env.h"

namespace brhpo {

struct TrainRequest {
  // A new run's configuration: world, preset, config file, algo, steps, seed, --set lines.
  ConfigSources sources;
  std::string out;  // a new run's directory ("" = DefaultRunDirectory)
  // An existing run to continue ("" = a new run). Only sources.steps (a new budget) and
  // sources.sets may be given with it.
  std::string resume;
};

// What training needs from outside the agent: the tasks (sim/) and world files (worlds/),
// which the caller joins.
struct TrainWorld {
  // A fresh environment of the config's world, with its noise_sigma (negative: the world's
  // own); called twice: training and evaluation.
  std::function<std::unique_ptr<GoalEnv>(const std::string& world, double noise_sigma)> make_env;
  // Called with the evaluation environment before every evaluation (Trainer::set_before_eval).
  std::function<void(GoalEnv&)> before_eval;
  // The world file's `agent:` block (ResolveConfig).
  WorldAgentBlock agent_block;
};

// Throws brhpo::Error for a resume request with flags that only a new run takes, and the
// errors of ResolveConfig, the environments, the run directory and its lock (another process
// training the run), the checkpoints and the trainer.
TrainLoopResult TrainRun(const TrainRequest& request, const TrainWorld& world);

}  // namespace brhpo
