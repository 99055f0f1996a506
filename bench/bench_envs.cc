// Environment benchmarks: steps per second of every task under random actions.
//
// `brhpo bench envs [--world NAME_OR_FILE] [--seconds S] [--json]`: for each task (all shipped
// worlds, or the one given), one environment takes uniform random actions from a fixed seed
// for about S seconds, resetting at each episode end (resets are counted in the time). Before
// the timed part a short warm-up runs. Figures: `<World>_env_steps_per_s` and
// `<World>_us_per_step` and `<World>_sim_s_per_wall_s` (simulated seconds per wall-clock second:
// steps/s times the control period).
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/random_actions.h"
#include "common/text.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::bench {

namespace {

void RunEnvs(const Options& options, Report& report) {
  std::vector<std::string> worlds;
  if (!options.world.empty()) {
    worlds.push_back(options.world);
  } else {
    for (const std::string& path : ShippedWorldFiles()) worlds.push_back(path);
  }
  report.Line("env steps per second, uniform random actions, " + FormatNumber(options.seconds) +
              " s per task (resets included)");
  for (const std::string& world : worlds) {
    auto env = MakeEnv(world);
    const double rate = RandomActionStepsPerSecond(*env, options.seconds, 12345);
    report.Line(env->name() + ": obs " + std::to_string(env->observation_dim()) + ", action " +
                std::to_string(env->action_dim()) + ", control period " +
                FormatNumber(env->control_period()) + " s");
    report.Figure(env->name() + "_env_steps_per_s", rate, "steps/s");
    report.Figure(env->name() + "_us_per_step", 1e6 / rate, "us");
    report.Figure(env->name() + "_sim_s_per_wall_s", rate * env->control_period(), "x");
  }
}

}  // namespace

void RegisterEnvBenchmarks() {
  Register(Benchmark{"envs", "env steps per second of each task (or --world) under random actions",
                     RunEnvs});
}

}  // namespace brhpo::bench
