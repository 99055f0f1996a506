// MakeEnv: a world file (or a shipped world's name) -> a ready goal environment.
//
// This is the one entry point the trainer, the app and the benchmarks use; everything they
// need beyond it is the GoalEnv contract of sim/env.h. sim/tasks/README.md documents, for each
// task, the observation layout, psi(s), reward, success, episode length and noise option.
//
//   auto env = brhpo::MakeEnv("PointMaze");           // a shipped world by name
//   auto env = brhpo::MakeEnv("my_maze.yaml", opts);  // or a world file
//   brhpo::Rng rng(7);
//   brhpo::ResetResult r;  env->Reset(rng, brhpo::GoalMode::kTrain, &r);
//   brhpo::StepResult s;   env->Step(action, &s);
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/env.h"
#include "worlds/loader/world_spec.h"

namespace brhpo {

struct EnvOptions {
  // Overrides the world's noise_sigma (m): N(0, sigma) is added to the robot's (x, y) after
  // every control step (the tip's reported x, y, z for the arm tasks). 0 turns it off.
  // Negative or non-finite values are refused by MakeEnv with a brhpo::Error.
  std::optional<double> noise_sigma;
  // When true, Reset and every Step update TaskEnv::visual_poses() (one pose per visual of
  // Snapshot(), for recording an episode and re-rendering it without physics). Off by default
  // because it costs a pass over every visual per step.
  bool record_poses = false;
  // Moves every evaluation episode's start (GoalMode::kEval) to this (x, y), m, in the world
  // frame (the start cell's centre is the origin), with the usual reset noise: a diagnostic
  // (`brhpo eval --start`) that asks whether a policy gets on from a given place. Maze worlds
  // only, and the point must lie in a floor cell (free, start or goal); training starts are
  // unchanged. MakeEnv refuses anything else with a brhpo::Error naming the place.
  std::optional<Eigen::Vector2d> eval_start;
};

// Options whose noise_sigma overrides the world's when sigma >= 0; a negative sigma keeps the
// world's own (the training config's "world", BrhpoConfig::noise_sigma).
EnvOptions NoiseOptions(double sigma);

// A GoalEnv built from a WorldSpec, with the extras the trainer and renderer may use.
// Everything GoalEnv promises holds; in addition:
//   - name() is the world's name (WorldSpec::name, e.g. "AntMaze");
//   - evaluation goals of a world whose eval pick is kCycle are taken in order, episode n of
//     GoalMode::kEval since construction (or since set_eval_episode) using points[n % size];
//     kRandom worlds draw one with the Reset rng.
class TaskEnv : public GoalEnv {
 public:
  // The world this environment runs (immutable).
  virtual const WorldSpec& spec() const = 0;
  // The noise sigma in effect (world value or EnvOptions override), m.
  virtual double noise_sigma() const = 0;
  // Names of the visuals, in the order of Snapshot().visuals and of visual_poses().
  virtual const std::vector<std::string>& visual_names() const = 0;
  // With EnvOptions::record_poses: the pose of every visual after the last Reset/Step as
  // 7 numbers each (px, py, pz, qw, qx, qy, qz), the layout of Trajectory::poses;
  // (7 * visual_names().size()). Empty when recording is off.
  virtual const Eigen::VectorXf& visual_poses() const = 0;
  // The index of the next evaluation episode (kCycle worlds).
  virtual void set_eval_episode(int index) = 0;
};

// Builds the environment of a loaded world. Throws brhpo::Error when the world's robot cannot
// be loaded or simulated, when the robot does not fit the world kind (a maze needs a floating
// base or x/y slide joints; an arm world a fixed base), or on bad options.
std::unique_ptr<TaskEnv> MakeEnv(const WorldSpec& spec, const EnvOptions& options = {});

// Same, from a shipped world's name ("AntMaze") or a path to a .yaml world file (see
// LoadWorldByNameOrPath). Throws brhpo::Error with the file, line and field on a bad file.
std::unique_ptr<TaskEnv> MakeEnv(const std::string& name_or_file, const EnvOptions& options = {});

}  // namespace brhpo
