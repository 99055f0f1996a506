// Training benchmark: end-to-end training throughput.
//
// `brhpo bench train [--world NAME_OR_FILE] [--seconds S] [--json] [--set key=value ...]`
// builds the trainer exactly as `brhpo train` does (the world's defaults, paper-size replays,
// both levels' updates) and runs it through the uniform start phase (start_steps, default
// 2000 here so that the replay holds data and every update is running), then times S seconds
// (at least 1000 steps) of training. Evaluations are pushed out of the timed window.
// Figures: env_steps_per_s (the training rate: acting, env steps, both levels' updates),
// env_only_steps_per_s (the same env with random actions and no learning, the comparator),
// learning_share (fraction of the training time not spent in the env), and hours_for_3M_steps
// against the paper's 12.75 h on AntMaze (65 steps/s on a GPU workstation).
// env_steps_per_cpu_s (steps per CPU-second of the process, all threads) hardly depends on the
// other jobs of a shared machine; idle_machine_estimate_steps_per_s = that times `threads`.
// --set algo=sac|brhpo|..., start_steps=N, threads=1|2 and any other config key are honoured.
#include <cstdlib>
#include <string>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/trainer.h"
#include "bench/bench.h"
#include "bench/random_actions.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::bench {
namespace {

// The 1-minute load average (to report with the figures).
double LoadAverage() {
  double load[1] = {0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

void RunTrainBench(const Options& options, Report& report) {
  const std::string world = options.world.empty() ? "AntMaze" : options.world;
  // As `brhpo train --world W` resolves it, with a short start phase and the bench's --param.
  ConfigSources sources;
  sources.world = world;
  sources.sets.push_back("start_steps=2000");
  for (const auto& [key, value] : options.params) sources.sets.push_back(key + "=" + value);
  BrhpoConfig config = ResolveConfig(
      sources, [](const std::string& w) { return LoadWorldByNameOrPath(w).agent.Assignments(); });
  config.steps = 1LL << 40;
  config.eval_every = 1LL << 40;  // no evaluation inside the timed window
  config.checkpoint_every = 0;

  auto env = MakeEnv(world);
  auto eval_env = MakeEnv(world);
  const double env_rate = RandomActionStepsPerSecond(*env, options.seconds / 2, 1);
  Trainer trainer(config, env.get(), eval_env.get());

  // Start phase (not timed): random subgoals and actions, updates already running.
  const double warm_start = NowSeconds();
  while (trainer.env_steps() < config.start_steps) trainer.Step();
  const double warm_s = NowSeconds() - warm_start;

  // Timed: policy actions, env steps, low update every step, high update every k.
  const int64_t s0 = trainer.env_steps();
  const int64_t low0 = trainer.agent().low().update_count();
  const int64_t high0 = trainer.agent().high() ? trainer.agent().high()->update_count() : 0;
  const Sac::HandOffs hand0 = trainer.agent().low().hand_offs();
  const double load_before = LoadAverage();
  const double start = NowSeconds();
  const double cpu_start = ProcessCpuSeconds();
  double now = start;
  while (now - start < options.seconds || trainer.env_steps() - s0 < 1000) {
    for (int i = 0; i < 50; ++i) trainer.Step();
    now = NowSeconds();
  }
  const double cpu_s = ProcessCpuSeconds() - cpu_start;
  const double steps = static_cast<double>(trainer.env_steps() - s0);
  const double rate = steps / (now - start);
  const int64_t low_updates = trainer.agent().low().update_count() - low0;
  const int64_t high_updates =
      (trainer.agent().high() ? trainer.agent().high()->update_count() : 0) - high0;

  report.Line("training throughput on " + env->name() + ", algo " + AlgoName(config.algo) + ", k " +
              std::to_string(config.k) + ", batch " + std::to_string(config.batch_size) +
              ", threads " + std::to_string(config.threads) + "; start phase of " +
              std::to_string(config.start_steps) + " steps took " + std::to_string(warm_s) +
              " s (untimed)");
  report.Line("timed " + std::to_string(static_cast<int64_t>(steps)) +
              " steps: " + std::to_string(low_updates) + " low-level and " +
              std::to_string(high_updates) + " high-level updates");
  report.Line("load average " + std::to_string(load_before) + " before, " +
              std::to_string(LoadAverage()) + " after the timed window; the process used " +
              std::to_string(cpu_s / (now - start)) + " CPUs on average");
  const Sac::HandOffs hand1 = trainer.agent().low().hand_offs();
  if (const int64_t offered = hand1.offered - hand0.offered; offered > 0) {
    // How often the low-level update's second thread was late for its task, which the
    // calling thread then ran itself (serially).
    report.Figure("handoffs_run_by_caller",
                  static_cast<double>(hand1.run_by_caller - hand0.run_by_caller) / offered,
                  "of the low-level update's worker tasks");
  }
  report.Figure("env_steps_per_s", rate, "steps/s");
  // Load-independent: steps per CPU-second of this process, and the rate that would give on
  // `threads` otherwise idle cores (an estimate: a waiting thread's spin counts as CPU time, a
  // sleeping one's does not).
  report.Figure("env_steps_per_cpu_s", steps / cpu_s, "steps/CPU-s");
  report.Figure("idle_machine_estimate_steps_per_s", steps / cpu_s * config.threads, "steps/s");
  report.Figure("load_average", load_before, "");
  report.Figure("env_only_steps_per_s", env_rate, "steps/s");
  report.Figure("learning_share", 1.0 - rate / env_rate, "");
  report.Figure("low_updates_per_step", low_updates / steps, "");
  report.Figure("hours_for_3M_steps", 3e6 / rate / 3600.0, "h");
  report.Figure("speedup_vs_paper_65_steps_per_s", rate / 65.0, "x");
}

}  // namespace

void RegisterTrainBenchmarks() {
  Register(Benchmark{"train",
                     "end-to-end training env steps/s after the start phase (--world, default "
                     "AntMaze)",
                     RunTrainBench});
}

}  // namespace brhpo::bench
