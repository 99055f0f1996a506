// `brhpo train` and `brhpo eval`: argument parsing and wiring of MakeEnv, the
// trainer (agent/brhpo/trainer.h) and the run directory (agent/brhpo/run_directory.h).
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/evaluate.h"
#include "agent/brhpo/run_directory.h"
#include "agent/brhpo/trainer.h"
#include "app/commands.h"
#include "common/error.h"
#include "common/text.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::app {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnStopSignal(int sig) {
  // First signal: finish the episode, checkpoint, exit. Second: leave at once.
  if (g_stop.exchange(true)) _exit(128 + sig);
}

void PrintEval(const std::string& label, const EvalResult& e) {
  const EvalMetrics& m = e.metrics;
  std::printf(
      "%s step %lld: success_final %.2f  (any step %.2f)  final_distance %.3f  return %.2f"
      "  reachability %.3f  (%d episodes)\n",
      label.c_str(), static_cast<long long>(e.train_step), m.success_final, m.success,
      m.final_distance, m.episode_return, m.reachability, m.episodes);
  std::fflush(stdout);
}

struct TrainArgs {
  std::string world;
  std::string algo;
  int64_t steps = 0;
  int64_t seed = -1;
  std::vector<std::string> sets;
  std::string config_file;
  std::string out;
  std::string resume;
  std::string preset = "default";
};

BrhpoConfig ResolveConfig(const TrainArgs& a) {
  ConfigSources sources;
  sources.world = a.world;
  sources.preset = a.preset;
  sources.config_file = a.config_file;
  sources.algo = a.algo;
  sources.steps = a.steps;
  sources.seed = a.seed;
  sources.sets = a.sets;
  return brhpo::ResolveConfig(
      sources, [](const std::string& w) { return LoadWorldByNameOrPath(w).agent.Assignments(); });
}

void RunTrain(const TrainArgs& a) {
  BrhpoConfig config;
  std::unique_ptr<RunLock> lock;  // one writer per run, held until RunTrain returns
  std::unique_ptr<RunDirectory> dir;
  if (!a.resume.empty()) {
    if (!a.world.empty() || !a.algo.empty() || a.seed >= 0 || !a.config_file.empty() ||
        !a.out.empty() || a.preset != "default") {
      throw Error(
          "--resume takes the run's own configuration; only --steps and --set may be "
          "given with it");
    }
    dir = std::make_unique<RunDirectory>(RunDirectory::Open(a.resume));  // reads, writes nothing
    lock = std::make_unique<RunLock>(RunLock::Acquire(a.resume));
    config = dir->config();
    if (a.steps > 0) config.steps = a.steps;
    for (const std::string& s : a.sets) ApplyConfigAssignment(&config, s);
    config.Validate();
  } else {
    config = ResolveConfig(a);
  }

  auto env = MakeEnv(config.world);
  auto eval_env = MakeEnv(config.world);
  Trainer trainer(config, env.get(), eval_env.get());
  trainer.set_before_eval([](GoalEnv& e) { static_cast<TaskEnv&>(e).set_eval_episode(0); });

  double wall_before = 0;
  if (dir) {
    const ResumePoint point = FindResumePoint(dir->path());
    for (const std::string& skipped : point.skipped) {
      std::printf("skipped %s\n", skipped.c_str());
    }
    if (!point.skipped.empty()) std::printf("resuming from %s\n", point.path.c_str());
    wall_before = dir->Resume(&trainer, point.checkpoint);
    dir->WriteConfig(config);
    std::printf("resuming %s at step %lld of %lld\n", dir->path().c_str(),
                static_cast<long long>(trainer.env_steps()), static_cast<long long>(config.steps));
  } else {
    const std::string out = a.out.empty() ? DefaultRunDirectory(config) : a.out;
    dir = std::make_unique<RunDirectory>(RunDirectory::Create(out, config));
    lock = std::make_unique<RunLock>(RunLock::Acquire(out));
    std::printf("training %s on %s for %lld steps (seed %llu): run directory %s\n",
                AlgoName(config.algo).c_str(), config.world.c_str(),
                static_cast<long long>(config.steps), static_cast<unsigned long long>(config.seed),
                dir->path().c_str());
  }
  std::fflush(stdout);

  // Progress: a live line on a terminal, plain lines every 10 s otherwise.
  const bool tty = isatty(fileno(stderr)) != 0;
  int64_t start_steps = trainer.env_steps();
  double start_wall = wall_before;
  float last_success = -1;
  TrainLoopOptions options;
  options.progress_seconds = tty ? 0.5 : 10.0;
  options.stop = &g_stop;
  options.progress = [&](const Trainer& t, double wall) {
    const double rate = wall > start_wall ? (t.env_steps() - start_steps) / (wall - start_wall) : 0;
    const double eta = rate > 0 ? (t.config().steps - t.env_steps()) / rate : -1;
    char line[256];
    char success[16] = "-";
    if (last_success >= 0) std::snprintf(success, sizeof(success), "%.2f", last_success);
    std::snprintf(line, sizeof(line),
                  "step %lld/%lld  %.0f steps/s  ETA %s  last success_final %s  mean R %.3f",
                  static_cast<long long>(t.env_steps()), static_cast<long long>(t.config().steps),
                  rate, FormatDuration(eta).c_str(), success, t.last_episode().reachability);
    if (tty) {
      std::fprintf(stderr, "\r%-100s", line);
    } else {
      std::fprintf(stderr, "[train] %s\n", line);
    }
    std::fflush(stderr);
  };
  // Evaluations are printed as they happen, on their own line.
  options.on_episode = [&](const Trainer& t) {
    if (!t.eval_finished()) return;
    last_success = t.last_eval().metrics.success_final;
    if (tty) std::fprintf(stderr, "\n");
    PrintEval("eval", t.last_eval());
  };

  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  const TrainLoopResult result = TrainInRunDirectory(&trainer, dir.get(), options, wall_before);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (tty) std::fprintf(stderr, "\n");
  if (result.interrupted) {
    std::printf("interrupted at step %lld: checkpoint %s\nresume with: brhpo train --resume %s\n",
                static_cast<long long>(trainer.env_steps()), result.last_checkpoint.c_str(),
                dir->path().c_str());
  } else {
    std::printf("done: %lld steps in %s; checkpoint %s\n",
                static_cast<long long>(trainer.env_steps()), FormatDuration(result.wall_s).c_str(),
                result.last_checkpoint.c_str());
  }
}

struct EvalArgs {
  std::string run;
  std::string checkpoint;
  int episodes = 0;
  bool json = false;
  bool record = false;
  bool stochastic = false;
};

void RunEval(const EvalArgs& a) {
  RunDirectory dir = RunDirectory::Open(a.run);
  const BrhpoConfig& config = dir.config();
  const std::string path = ResolveCheckpoint(a.run, a.checkpoint);
  auto env = MakeEnv(config.world);
  const TrainedPolicy policy = LoadTrainedPolicy(Checkpoint::Load(path), config, EnvSpec::Of(*env));
  const int64_t step = policy.env_steps;
  const int episodes = a.episodes > 0 ? a.episodes : config.eval_episodes;
  env->set_eval_episode(0);
  Rng rng = EvalRng(config.seed);
  Rng explore(config.seed + 1);  // --stochastic only
  const EvalResult result = Evaluate(*env, *policy.agent, episodes, a.record ? episodes : 0, rng,
                                     step, nullptr, a.stochastic ? &explore : nullptr);
  if (a.record) dir.WriteTrajectories(result);
  if (a.json) {
    nlohmann::json j;
    j["checkpoint"] = path;
    j["step"] = step;
    j["episodes"] = result.metrics.episodes;
    j["success_final"] = result.metrics.success_final;
    j["success"] = result.metrics.success;
    j["final_distance"] = result.metrics.final_distance;
    j["return"] = result.metrics.episode_return;
    j["reachability"] = result.metrics.reachability;
    j["stochastic"] = a.stochastic;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s\n", path.c_str());
    PrintEval(a.stochastic ? "eval (stochastic actions)" : "eval", result);
  }
}

}  // namespace

void RegisterTrainCommands(CLI::App& app) {
  auto targs = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand(
      "train", "Train BrHPO (or a variant/baseline) on a world; writes one run directory");
  train->add_option("--world", targs->world,
                    "world name or .yaml file (default AntMaze, the paper's headline task)");
  train->add_option("--algo", targs->algo, "brhpo, vanilla, noreg, nobonus, sac or released");
  train->add_option("--steps", targs->steps, "env steps of training")->check(CLI::PositiveNumber);
  train->add_option("--seed", targs->seed, "random seed")->check(CLI::NonNegativeNumber);
  train->add_option("--set", targs->sets, "override a config key: --set key=value (repeatable)");
  train->add_option("--config", targs->config_file, "config file (key = value lines)");
  train->add_option("--out", targs->out, "run directory (default runs/<world>/<time>-s<seed>)");
  train->add_option("--resume", targs->resume, "continue the run in this directory");
  train
      ->add_option("--preset", targs->preset,
                   "paper: the paper's literal constants for the scales it leaves open (the "
                   "world's subgoal box, env-unit high level, no clipping, ...); default: the "
                   "project's measured defaults")
      ->check(CLI::IsMember({"default", "paper"}))
      ->capture_default_str();
  train->callback([targs] { RunTrain(*targs); });

  auto eargs = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval", "Evaluate a run's checkpoint and print the metrics");
  eval->add_option("run", eargs->run, "run directory")->required();
  eval->add_option("--checkpoint", eargs->checkpoint,
                   "checkpoint file, or best (the best evaluation's; default: the latest)");
  eval->add_option("--episodes", eargs->episodes, "episodes (default: the run's eval_episodes)")
      ->check(CLI::PositiveNumber);
  eval->add_flag("--json", eargs->json, "print one JSON object");
  eval->add_flag("--record", eargs->record, "also write the episodes under <run>/trajectories/");
  eval->add_flag("--stochastic", eargs->stochastic,
                 "sample actions at both levels as in training, not the policies' means (a "
                 "diagnostic; the run's eval.csv is always deterministic)");
  eval->callback([eargs] { RunEval(*eargs); });
}

}  // namespace brhpo::app
