// Training benchmark: end-to-end training throughput, and where its time goes.
//
// `brhpo bench train [--world NAME_OR_FILE] [--seconds S] [--json] [--set key=value ...]`
// builds the trainer exactly as `brhpo train` does (the world's defaults, paper-size replays,
// both levels' updates) and runs it through the uniform start phase (start_steps, default
// 2000 here so that the replay holds data and every update is running), then times about S
// seconds in rounds of three blocks: 50 training steps (profiled part by part), 50 low-level
// updates back to back on the same agent, and 50 random-action steps of another copy of the
// env. Evaluations are pushed out of the timed window.
// Figures: env_steps_per_s (the training rate: acting, env steps, both levels' updates, over
// the training blocks' time), predicted_steps_per_s (1 / (update alone + env step alone), both
// from the same rounds) and share_of_prediction, update_in_training_vs_alone and
// env_in_training_vs_alone (what interleaving costs each part), other_share (the step's time
// outside the env step and the low update), env_only_steps_per_s (the env alone),
// learning_share (the training time not spent in an env step's worth of the env alone), and
// hours_for_3M_steps against the paper's 12.75 h on AntMaze (65 steps/s on a GPU workstation).
// env_steps_per_cpu_s (training steps per CPU-second of the process, all threads) hardly
// depends on the other jobs of a shared machine; idle_machine_estimate_steps_per_s = that
// times `threads`.
// --set algo=sac|brhpo|..., start_steps=N, threads=1|2 and any other config key are honoured.
#include <cstdlib>
#include <string>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/trainer.h"
#include "bench/bench.h"
#include "bench/random_actions.h"
#include "common/rng.h"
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
  const double env_rate = RandomActionStepsPerSecond(*env, options.seconds / 4, 1);
  Trainer trainer(config, env.get(), eval_env.get());

  // Start phase (not timed): random subgoals and actions, updates already running.
  const double warm_start = NowSeconds();
  while (trainer.env_steps() < config.start_steps) trainer.Step();
  const double warm_s = NowSeconds() - warm_start;

  // Timed, in rounds of three blocks, so that drifts of the machine's speed (shared VMs
  // change by 2x within minutes) fall on all three alike:
  //   training: 50 trainer steps (policy actions, env steps, the low update every step, the
  //     high one every k), profiled part by part (StepProfile);
  //   updates: 50 low-level updates back to back (batch draw and SAC step, as in training, on
  //     the same agent and replay: the `bench sac` comparator without its own process);
  //   env: 50 steps of a third copy of the env under random actions.
  // The prediction 1 / (update + env step), from the last two, is what training would reach if
  // interleaving cost nothing; training / prediction says how much of it the trainer gets.
  auto probe_env = MakeEnv(world);
  RandomActionStepper probe(*probe_env, 7);
  StepProfile profile;
  trainer.set_profile(&profile);
  Rng extra_rng(12345);
  const int64_t s0 = trainer.env_steps();
  const int64_t low0 = trainer.agent().low().update_count();
  const int64_t high0 = trainer.agent().high() ? trainer.agent().high()->update_count() : 0;
  const Sac::HandOffs hand0 = trainer.agent().low().hand_offs();
  const double load_before = LoadAverage();
  const double start = NowSeconds();
  double train_s = 0, update_s = 0, env_s = 0, train_cpu_s = 0;
  int64_t extra_updates = 0, probe_steps = 0;
  double now = start;
  while (now - start < options.seconds || trainer.env_steps() - s0 < 1000) {
    const double c0 = ProcessCpuSeconds(), t0 = NowSeconds();
    for (int i = 0; i < 50; ++i) trainer.Step();
    const double t1 = NowSeconds();
    train_cpu_s += ProcessCpuSeconds() - c0;
    for (int i = 0; i < 50; ++i) trainer.agent().ExtraLowUpdate(extra_rng);
    const double t2 = NowSeconds();
    probe.Steps(50);
    now = NowSeconds();
    train_s += t1 - t0;
    update_s += t2 - t1;
    env_s += now - t2;
    extra_updates += 50;
    probe_steps += 50;
  }
  trainer.set_profile(nullptr);
  const double steps = static_cast<double>(trainer.env_steps() - s0);
  const double rate = steps / train_s;
  const int64_t low_updates = trainer.agent().low().update_count() - low0 - extra_updates;
  const int64_t high_updates =
      (trainer.agent().high() ? trainer.agent().high()->update_count() : 0) - high0;

  report.Line("training throughput on " + env->name() + ", algo " + AlgoName(config.algo) + ", k " +
              std::to_string(config.k) + ", batch " + std::to_string(config.batch_size) +
              ", threads " + std::to_string(config.threads) + "; start phase of " +
              std::to_string(config.start_steps) + " steps took " + std::to_string(warm_s) +
              " s (untimed)");
  report.Line("timed " + std::to_string(static_cast<int64_t>(steps)) + " steps: " +
              std::to_string(low_updates) + " low-level and " + std::to_string(high_updates) +
              " high-level updates, in " + std::to_string(train_s) + " s, alternated with " +
              std::to_string(extra_updates) + " back-to-back low-level updates and " +
              std::to_string(probe_steps) + " random-action env steps");
  report.Line("load average " + std::to_string(load_before) + " before, " +
              std::to_string(LoadAverage()) + " after the timed window; training used " +
              std::to_string(train_cpu_s / train_s) + " CPUs on average");
  const double us = 1e6 / steps;  // microseconds per training step, per second of a part
  const double low_us = profile.low.count > 0 ? 1e6 / profile.low.count : 0.0;
  const double rest = profile.total - profile.act - profile.env - profile.observe -
                      profile.low.sample - profile.low.step - profile.high.sample -
                      profile.high.step;
  report.Line(
      Fmt("a training step, %.0f us: env %.0f, act %.0f, observe %.0f, low update %.0f "
          "(batch draw %.0f), high update %.0f per step (batch draw %.0f), the rest %.0f",
          profile.total * us, profile.env * us, profile.act * us, profile.observe * us,
          (profile.low.sample + profile.low.step) * us, profile.low.sample * us,
          (profile.high.sample + profile.high.step) * us, profile.high.sample * us, rest * us));
  const double update_alone_us = 1e6 * update_s / extra_updates;
  const double env_alone_us = 1e6 * env_s / probe_steps;
  const double in_loop_update_us = (profile.low.sample + profile.low.step) * low_us;
  const double in_loop_env_us = profile.env * us;
  report.Line(
      Fmt("the same parts alone: low update %.0f us back to back (%.0f in training), env "
          "step %.0f us (%.0f in training)",
          update_alone_us, in_loop_update_us, env_alone_us, in_loop_env_us));
  const Sac::HandOffs hand1 = trainer.agent().low().hand_offs();
  if (const int64_t offered = hand1.offered - hand0.offered; offered > 0) {
    // How often the low-level update's second thread was late for its task, which the
    // calling thread then ran itself (serially). (The back-to-back updates count too.)
    report.Figure("handoffs_run_by_caller",
                  static_cast<double>(hand1.run_by_caller - hand0.run_by_caller) / offered,
                  "of the low-level update's worker tasks");
  }
  const double predicted = 1e6 / (update_alone_us + env_alone_us);
  report.Figure("env_steps_per_s", rate, "steps/s");
  report.Figure("predicted_steps_per_s", predicted, "steps/s (1 / (update alone + env alone))");
  report.Figure("share_of_prediction", rate / predicted, "");
  // What each part costs in training against alone (1 = no interleaving cost).
  report.Figure("update_in_training_vs_alone", in_loop_update_us / update_alone_us, "");
  report.Figure("env_in_training_vs_alone", in_loop_env_us / env_alone_us, "");
  // The step's time outside the env step and the low update (acting, storing, the high
  // update, bookkeeping), as a share of the step.
  report.Figure("other_share",
                1.0 - (profile.env + profile.low.sample + profile.low.step) / profile.total, "");
  // Load-independent: steps per CPU-second of the training blocks, and the rate that would
  // give on `threads` otherwise idle cores (an estimate: a waiting thread's spin counts as CPU
  // time, a sleeping one's does not).
  report.Figure("env_steps_per_cpu_s", steps / train_cpu_s, "steps/CPU-s");
  report.Figure("idle_machine_estimate_steps_per_s", steps / train_cpu_s * config.threads,
                "steps/s");
  report.Figure("load_average", load_before, "");
  report.Figure("env_only_steps_per_s", 1e6 / env_alone_us, "steps/s");
  report.Figure("env_only_steps_per_s_before", env_rate, "steps/s (measured before training)");
  report.Figure("learning_share", 1.0 - rate * env_alone_us * 1e-6, "");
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
