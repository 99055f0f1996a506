// `brhpo train` and `brhpo eval`: argument parsing and wiring of sim/tasks' MakeEnv and the
// world files' agent blocks into a training run (agent/brhpo/train_run.h), and of a run's
// checkpoint into its evaluation (agent/brhpo/checkpoint_eval.h, agent/brhpo/run_directory.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agent/brhpo/checkpoint_eval.h"
#include "agent/brhpo/goal_approach.h"
#include "agent/brhpo/high_qmap.h"
#include "agent/brhpo/low_probe.h"
#include "agent/brhpo/run_directory.h"
#include "agent/brhpo/train_run.h"
#include "agent/brhpo/trainer.h"
#include "agent/sac/checkpoint.h"
#include "app/commands.h"
#include "common/error.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::app {
namespace {

// The tasks (sim/tasks) and the world files' agent blocks (worlds/) a training run needs.
TrainWorld TaskWorld() {
  TrainWorld world;
  world.make_env = [](const std::string& name, double noise_sigma) -> std::unique_ptr<GoalEnv> {
    return MakeEnv(name, NoiseOptions(noise_sigma));
  };
  world.before_eval = [](GoalEnv& e) { static_cast<TaskEnv&>(e).set_eval_episode(0); };
  world.agent_block = [](const std::string& w) {
    return LoadWorldByNameOrPath(w).agent.Assignments();
  };
  return world;
}

struct EvalArgs {
  std::string run;
  std::string checkpoint;
  int episodes = 0;
  bool json = false;
  bool record = false;
  bool stochastic = false;
  std::vector<std::string> goals;  // --goal X,Y[,Z], repeatable
  std::string start;               // --start X,Y
};

// "66,0" -> {66, 0}: numbers separated by commas, finite, `count` of them.
std::vector<double> ParsePoint(const std::string& text, const std::string& flag, int count,
                               const std::string& what) {
  std::vector<double> v;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string field = text.substr(at, comma - at);
    char* end = nullptr;
    const double x = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(x)) {
      throw Error(Location{"", 0, 0, flag}, "'" + text +
                                                "': expected finite numbers separated by commas "
                                                "(x,y" +
                                                (count == 3 ? ",z" : "") + "), got '" + field +
                                                "'");
    }
    v.push_back(x);
    at = comma + 1;
  }
  if (static_cast<int>(v.size()) != count) {
    throw Error(Location{"", 0, 0, flag}, "'" + text + "': " + what + " has " +
                                              std::to_string(count) + " numbers, got " +
                                              std::to_string(v.size()));
  }
  return v;
}

// --goal: the evaluation asks for these goals in turn (episode n: goals[n % size]) instead of
// the world's eval_goals. Each must have the world's goal size and, in a maze, lie on its floor.
EvalGoalsSpec EvalGoalsFromFlags(const WorldSpec& world, const std::vector<std::string>& goals) {
  EvalGoalsSpec spec;
  spec.pick = EvalPick::kCycle;
  for (const std::string& text : goals) {
    const std::vector<double> p =
        ParsePoint(text, "--goal", world.goal_dim, world.name + "'s goal");
    if (world.kind == WorldKind::kMaze && !IsFree(world, p[0], p[1])) {
      throw Error(Location{"", 0, 0, "--goal"},
                  "'" + text + "' is not on the floor of " + world.name + " (" +
                      DescribePlace(world, p[0], p[1]) + "); no episode could reach it");
    }
    spec.points.push_back(Eigen::Map<const Eigen::VectorXd>(p.data(), world.goal_dim));
  }
  return spec;
}

// The run's world with --goal's goals and --start's start in place of its own (eval, qmap).
struct EvalWorld {
  WorldSpec world;
  EnvOptions options;
};
EvalWorld EvalWorldFromFlags(const BrhpoConfig& config, const std::vector<std::string>& goals,
                             const std::string& start) {
  EvalWorld w{LoadWorldByNameOrPath(config.world), NoiseOptions(config.noise_sigma)};
  if (!goals.empty()) w.world.eval_goals = EvalGoalsFromFlags(w.world, goals);
  if (!start.empty()) {
    const std::vector<double> p = ParsePoint(start, "--start", 2, "a start");
    w.options.eval_start = Eigen::Vector2d(p[0], p[1]);
  }
  return w;
}

void RunEval(const EvalArgs& a) {
  RunDirectory dir = RunDirectory::Open(a.run);
  const std::string path = ResolveCheckpoint(a.run, a.checkpoint);
  const EvalWorld w = EvalWorldFromFlags(dir.config(), a.goals, a.start);
  auto env = MakeEnv(w.world, w.options);
  env->set_eval_episode(0);
  CheckpointEvalOptions options;
  options.episodes = a.episodes > 0 ? a.episodes : dir.config().eval_episodes;
  options.record = a.record ? options.episodes : 0;
  options.stochastic = a.stochastic;
  const EvalResult result = EvaluateCheckpoint(path, dir.config(), *env, options);
  if (a.record) dir.WriteTrajectories(result);
  if (a.json) {
    std::printf("%s\n", EvalJson(result, path, a.stochastic, w.options.eval_start).c_str());
  } else {
    std::string label = a.stochastic ? "eval (stochastic actions)" : "eval";
    if (w.options.eval_start) {
      char from[64];
      std::snprintf(from, sizeof from, " from (%g, %g)", w.options.eval_start->x(),
                    w.options.eval_start->y());
      label += from;
    }
    std::printf("%s\n%s\n", path.c_str(), FormatEvalLine(label, result).c_str());
  }
}

struct SubtasksArgs {
  std::string run;
  int64_t from = 0, to = -1;
};

void RunSubtasks(const SubtasksArgs& a) {
  const BrhpoConfig config = ReadRunConfig(a.run);
  const WorldSpec world = LoadWorldByNameOrPath(config.world);
  const double radius = world.success_radius;
  const std::vector<Trajectory> t = ReadRecordedTrajectoriesBetween(a.run, a.from, a.to);
  std::printf("%s: %zu recorded evaluation episodes, steps %lld to %lld, success radius %g\n",
              a.run.c_str(), t.size(), static_cast<long long>(t.front().train_step),
              static_cast<long long>(t.back().train_step), radius);
  std::printf("%s", FormatGoalApproach(GoalApproach(t, radius)).c_str());
  if (world.kind == WorldKind::kMaze) {
    // Where the episodes ended, by maze cell (a trap shows as the cell most of them end in).
    const auto place = [&world](const Eigen::VectorXf& end) {
      return end.size() >= 2 ? DescribePlace(world, end[0], end[1]) : std::string("?");
    };
    std::printf("\n%s", FormatEpisodeEnds(EpisodeEnds(t, place)).c_str());
  }
}

struct ProbeArgs {
  std::string run;
  std::string checkpoint;
  int episodes = 0;
  std::vector<double> distances;
  int directions = 8;
};

void RunProbe(const ProbeArgs& a) {
  RunDirectory dir = RunDirectory::Open(a.run);
  const std::string path = ResolveCheckpoint(a.run, a.checkpoint);
  auto env = MakeEnv(dir.config().world, NoiseOptions(dir.config().noise_sigma));
  env->set_eval_episode(0);
  const TrainedPolicy policy =
      LoadTrainedPolicy(Checkpoint::Load(path), dir.config(), EnvSpec::Of(*env));
  LowProbeOptions options;
  options.episodes = a.episodes > 0 ? a.episodes : dir.config().eval_episodes;
  options.directions = a.directions;
  options.distances =
      a.distances.empty() ? DefaultProbeDistances(policy.agent->spec().subgoal_space) : a.distances;
  Rng rng = EvalRng(dir.config().seed);  // the run's evaluation episodes
  const LowProbeResult result = ProbeLowLevel(*env, *policy.agent, options, rng);
  std::printf(
      "%s (step %lld): the low level driven towards fixed subgoals from its evaluation's "
      "subtask starts, %d directions each\n%s",
      path.c_str(), static_cast<long long>(policy.env_steps), options.directions,
      FormatLowProbe(result).c_str());
}

struct QMapArgs {
  std::string run;
  std::string checkpoint;
  std::vector<std::string> goals;
  std::string start;
  int cells = 21;
};

void RunQMap(const QMapArgs& a) {
  RunDirectory dir = RunDirectory::Open(a.run);
  const std::string path = ResolveCheckpoint(a.run, a.checkpoint);
  if (a.goals.size() > 1) {
    throw Error(Location{"", 0, 0, "--goal"},
                "qmap maps one goal, got " + std::to_string(a.goals.size()));
  }
  const EvalWorld w = EvalWorldFromFlags(dir.config(), a.goals, a.start);
  auto env = MakeEnv(w.world, w.options);
  env->set_eval_episode(0);
  const TrainedPolicy policy =
      LoadTrainedPolicy(Checkpoint::Load(path), dir.config(), EnvSpec::Of(*env));
  if (!policy.agent->hierarchical()) {
    throw Error(Location{path, 0, 0, ""},
                "qmap needs a high level; this run is flat SAC (algo sac)");
  }
  // The state: the first evaluation episode's reset (the run's evaluation generator), at S or
  // at --start, for the world's first evaluation goal or --goal's.
  Rng rng = EvalRng(dir.config().seed);
  ResetResult reset;
  env->Reset(rng, GoalMode::kEval, &reset);
  HighQMapOptions options;
  options.cells = a.cells;
  const HighQMap map =
      MapHighQ(*policy.agent, reset.observation, reset.achieved_goal, reset.desired_goal, options);
  std::function<bool(double, double)> free;
  if (w.world.kind == WorldKind::kMaze) {
    free = [&w](double x, double y) { return IsFree(w.world, x, y); };
  }
  std::printf("%s (step %lld)\n%s", path.c_str(), static_cast<long long>(policy.env_steps),
              FormatHighQMap(map, free).c_str());
}

// The positional run directory and --checkpoint of the commands that read a run's checkpoint.
void AddRunAndCheckpoint(CLI::App* cmd, std::string* run, std::string* checkpoint) {
  cmd->add_option("run", *run, "run directory")->required();
  cmd->add_option("--checkpoint", *checkpoint,
                  "checkpoint file, or best (the best evaluation's; default: the latest)");
}

}  // namespace

void RegisterTrainCommands(CLI::App& app) {
  auto t = std::make_shared<TrainRequest>();
  ConfigSources& s = t->sources;
  CLI::App* train = app.add_subcommand(
      "train", "Train BrHPO (or a variant/baseline) on a world; writes one run directory");
  train->add_option("--world", s.world,
                    "world name or .yaml file (default AntMaze, the paper's headline task)");
  train->add_option("--algo", s.algo, "brhpo, vanilla, noreg, nobonus, sac or released");
  train->add_option("--steps", s.steps, "env steps of training")->check(CLI::PositiveNumber);
  train->add_option("--seed", s.seed, "random seed")->check(CLI::NonNegativeNumber);
  train->add_option("--set", s.sets, "override a config key: --set key=value (repeatable)");
  train->add_option("--config", s.config_file, "config file (key = value lines)");
  train->add_option("--out", t->out, "run directory (default runs/<world>/<time>-s<seed>)");
  train->add_option("--resume", t->resume, "continue the run in this directory");
  train
      ->add_option("--preset", s.preset,
                   "paper: the paper's literal constants for the scales it leaves open (the "
                   "world's subgoal box, env-unit high level, no clipping, ...); default: the "
                   "project's measured defaults")
      ->check(CLI::IsMember(PresetNames()))
      ->capture_default_str();
  train->callback([t] { TrainRun(*t, TaskWorld()); });

  auto e = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval", "Evaluate a run's checkpoint and print the metrics");
  AddRunAndCheckpoint(eval, &e->run, &e->checkpoint);
  eval->add_option("--episodes", e->episodes, "episodes (default: the run's eval_episodes)")
      ->check(CLI::PositiveNumber);
  eval->add_flag("--json", e->json, "print one JSON object");
  eval->add_flag("--record", e->record, "also write the episodes under <run>/trajectories/");
  eval->add_flag("--stochastic", e->stochastic,
                 "sample actions at both levels as in training, not the policies' means (a "
                 "diagnostic; the run's eval.csv is always deterministic)");
  eval->add_option("--goal", e->goals,
                   "evaluate on this goal instead of the world's eval_goals: X,Y, or X,Y,Z where "
                   "the world's goals have three numbers; repeat it for several, taken in turn "
                   "(by_goal says how each went)");
  eval->add_option("--start", e->start,
                   "start every episode at X,Y (m, S is 0,0) instead of at S: a point on a "
                   "maze's floor (does the policy get on from there?)");
  eval->callback([e] { RunEval(*e); });

  auto q = std::make_shared<QMapArgs>();
  CLI::App* qmap = app.add_subcommand(
      "qmap",
      "The high level's critic over a grid of relative subgoals at one state, with the subgoal "
      "its policy asks for there and the grid's best: does the policy follow its critic, and "
      "does the critic see the walls? (the state: the first evaluation episode's start)");
  AddRunAndCheckpoint(qmap, &q->run, &q->checkpoint);
  qmap->add_option("--goal", q->goals, "the task goal X,Y (default: the world's first)");
  qmap->add_option("--start", q->start,
                   "the state: the robot at X,Y (m, S is 0,0) on a maze's floor (default S)");
  qmap->add_option("--cells", q->cells, "grid points per axis over the subgoal box (default 21)")
      ->check(CLI::Range(2, 201));
  qmap->callback([q] { RunQMap(*q); });

  auto st = std::make_shared<SubtasksArgs>();
  CLI::App* subtasks = app.add_subcommand(
      "subtasks",
      "Subtasks of a run's recorded evaluation episodes grouped by their start's distance to "
      "the goal: how far the subgoals asked to go, how far the agent went towards them, where "
      "they lay against the goal, where the subtasks ended (does the agent stay in the goal's ball "
      "once there?); in mazes also the "
      "cells the episodes ended in (where a trap holds the agent)");
  subtasks->add_option("run", st->run, "run directory")->required();
  subtasks->add_option("--from", st->from, "first training step (default 0)")
      ->check(CLI::NonNegativeNumber);
  subtasks->add_option("--to", st->to, "last training step (default: the last recorded)");
  subtasks->callback([st] { RunSubtasks(*st); });

  auto p = std::make_shared<ProbeArgs>();
  CLI::App* probe = app.add_subcommand(
      "probe",
      "Drive a checkpoint's low level alone towards fixed subgoals (each distance, in evenly "
      "spread directions) from every subtask start of its evaluation, and compare how far it "
      "goes with how far it goes under its own high level's subgoals, at the goal and on the way");
  AddRunAndCheckpoint(probe, &p->run, &p->checkpoint);
  probe->add_option("--episodes", p->episodes, "episodes (default: the run's eval_episodes)")
      ->check(CLI::PositiveNumber);
  probe
      ->add_option("--distances", p->distances,
                   "how far the fixed subgoals lie, goal units, comma-separated (default: 0.1, "
                   "0.25, 0.5 and 1 times the half-width of the run's subgoal box)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  probe->add_option("--directions", p->directions, "directions per distance (default 8)")
      ->check(CLI::PositiveNumber);
  probe->callback([p] { RunProbe(*p); });
}

}  // namespace brhpo::app
