#include "agent/brhpo/train_run.h"

#include <cstdio>
#include <utility>

#include "agent/brhpo/trainer.h"
#include "common/error.h"
#include "common/progress.h"
#include "common/stop_signal.h"
#include "common/text.h"

namespace brhpo {

TrainLoopResult TrainRun(const TrainRequest& request, const TrainWorld& world) {
  const ConfigSources& a = request.sources;
  const bool resuming = !request.resume.empty();
  BrhpoConfig config;
  std::unique_ptr<RunLock> lock;  // one writer per run, held until TrainRun returns
  std::unique_ptr<RunDirectory> dir;
  if (resuming) {
    if (!a.world.empty() || !a.algo.empty() || a.seed >= 0 || !a.config_file.empty() ||
        !request.out.empty() || a.preset != "default") {
      throw Error(
          "--resume takes the run's own configuration; only --steps and --set may be "
          "given with it");
    }
    dir = std::make_unique<RunDirectory>(RunDirectory::Open(request.resume));  // writes nothing
    lock = std::make_unique<RunLock>(RunLock::Acquire(request.resume));
    config = dir->config();
    if (a.steps > 0) config.steps = a.steps;
    for (const std::string& s : a.sets) ApplyConfigAssignment(&config, s);
    config.Validate();
  } else {
    config = ResolveConfig(a, world.agent_block);
  }

  auto env = world.make_env(config.world, config.noise_sigma);
  auto eval_env = world.make_env(config.world, config.noise_sigma);
  Trainer trainer(config, env.get(), eval_env.get());
  if (world.before_eval) trainer.set_before_eval(world.before_eval);

  double wall_before = 0;
  if (resuming) {
    const ResumePoint point = FindResumePoint(dir->path());
    for (const std::string& skipped : point.skipped) {
      std::printf("skipped %s\n", skipped.c_str());
    }
    if (!point.skipped.empty()) std::printf("resuming from %s\n", point.path.c_str());
    wall_before = dir->Resume(&trainer, point.checkpoint);
    dir->AdoptAsLatest(point.path);
    dir->WriteConfig(config);
    std::printf("resuming %s at step %lld of %lld\n", dir->path().c_str(),
                static_cast<long long>(trainer.env_steps()), static_cast<long long>(config.steps));
  } else {
    const std::string out = request.out.empty() ? DefaultRunDirectory(config) : request.out;
    dir = std::make_unique<RunDirectory>(RunDirectory::Create(out, config));
    lock = std::make_unique<RunLock>(RunLock::Acquire(out));
    std::printf("training %s on %s for %lld steps (seed %llu): run directory %s\n",
                AlgoName(config.algo).c_str(), config.world.c_str(),
                static_cast<long long>(config.steps), static_cast<unsigned long long>(config.seed),
                dir->path().c_str());
    if (!HasOwnDefaults(config.world)) {
      std::printf(
          "note: %s is not a shipped world: its settings start from AntMaze's defaults, then "
          "its agent: block, --config and --set (all in %s/config.txt)\n",
          WorldName(config.world).c_str(), dir->path().c_str());
    }
  }
  std::fflush(stdout);

  // Progress: a live line on a terminal, plain lines every 10 s otherwise.
  ProgressLine line(stderr, "[train] ");
  const int64_t start_steps = trainer.env_steps();
  const double start_wall = wall_before;
  float last_success = -1;
  TrainLoopOptions options;
  options.progress_seconds = line.rewrite() ? 0.5 : 10.0;
  options.progress = [&](const Trainer& t, double wall) {
    const double rate = wall > start_wall ? (t.env_steps() - start_steps) / (wall - start_wall) : 0;
    const double eta = rate > 0 ? (t.config().steps - t.env_steps()) / rate : -1;
    char text[256];
    char success[16] = "-";
    if (last_success >= 0) std::snprintf(success, sizeof(success), "%.2f", last_success);
    std::snprintf(text, sizeof(text),
                  "step %lld/%lld  %.0f steps/s  ETA %s  last success_final %s  mean R %.3f",
                  static_cast<long long>(t.env_steps()), static_cast<long long>(t.config().steps),
                  rate, FormatDuration(eta).c_str(), success, t.last_episode().reachability);
    line.Show(text);
  };
  // Evaluations are printed as they happen, on their own line.
  // A critic that diverges is named once per level, when its mean Q first passes its bound.
  bool warned[2] = {false, false};
  options.on_episode = [&](const Trainer& t) {
    for (int high = 0; high < 2; ++high) {
      if (warned[high]) continue;
      const std::string warning = CriticDivergenceWarning(t.last_episode(), t.config(), high);
      if (warning.empty()) continue;
      warned[high] = true;
      line.Break();
      std::printf("%s\n", warning.c_str());
      std::fflush(stdout);
    }
    if (!t.eval_finished()) return;
    last_success = t.last_eval().metrics.success_final;
    line.Break();
    std::printf("%s\n", FormatEvalLine("eval", t.last_eval()).c_str());
    std::fflush(stdout);
  };

  TrainLoopResult result;
  {
    const StopOnSignals stop;
    options.stop = stop.flag();
    result = TrainInRunDirectory(&trainer, dir.get(), options, wall_before);
  }
  line.Break();
  if (result.interrupted) {
    std::printf("interrupted at step %lld: checkpoint %s\nresume with: brhpo train --resume %s\n",
                static_cast<long long>(trainer.env_steps()), result.last_checkpoint.c_str(),
                dir->path().c_str());
  } else {
    std::printf("done: %lld steps in %s; checkpoint %s\n",
                static_cast<long long>(trainer.env_steps()), FormatDuration(result.wall_s).c_str(),
                result.last_checkpoint.c_str());
  }
  return result;
}

}  // namespace brhpo
