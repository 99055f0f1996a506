// WorldSpec: one task's world as plain, validated, immutable data (no Bullet).
//
// Built by LoadWorld (worlds/loader/world_loader.h) from a world file (worlds/README.md has the
// format); read by sim/tasks (to build the Bullet world and the GoalEnv), by render/ (previews)
// and by the trainer (the optional `agent:` defaults). Every invariant listed here has been
// checked by the loader, so users of a WorldSpec need not re-check them.
//
// Conventions (docs/tasks.md, "Conventions"): SI units, z up. A maze grid is read row by row
// from the top of the file; cell (row i, column j) is centred at x = (j - j_start) * S,
// y = (i - i_start) * S, S the cell size and (i_start, j_start) the start cell, so the robot
// starts at the origin and y grows down the file. Pure geometry helpers (cell centres, static
// boxes, IsFree, goal sampling, breadth-first paths) are in worlds/loader/world_geometry.h.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace brhpo {

// Maze worlds have a grid; arm worlds (Reacher3D, Pusher) have none.
enum class WorldKind { kMaze, kArm };

// What a grid cell is. Start and goal cells are free floor with a marker; a block cell is free
// floor with a movable block standing on it at reset; a chasm cell has no floor at the
// elevation (its floor is at z = 0, `elevation` below the platforms).
enum class CellKind { kFree, kWall, kStart, kGoal, kBlock, kChasm };

// Dense: reward = -||psi(s) - goal||. Sparse: reward = 0 if that distance <= success_radius,
// else -1.
enum class RewardKind { kDense, kSparse };

// How training goals are drawn (SampleTrainingGoal in world_geometry.h).
enum class GoalSampling {
  kFreeCells,  // a free cell uniformly (free, start, goal, block cells), then uniform inside it
  kBox,        // uniform on [box_low, box_high], rejecting (x, y) where !IsFree (walls, chasms)
  kList,       // one of `points`, uniformly at random
  kNormal,     // mean + sigma * N(0, 1) per axis (arm targets)
};

// Where a training episode starts (SampleTrainingStart in world_geometry.h). Evaluation
// episodes always start at the start cell.
enum class StartSampling {
  kStartCell,  // the start cell 'S', every episode (the default; no random draw)
  kFreeCells,  // a floor cell uniformly (free, start and goal cells: not walls, chasms or
               // blocks), the robot at its centre
};

// How an evaluation episode picks among several evaluation goals.
enum class EvalPick {
  kCycle,   // episode n uses points[n % size] (EvalGoal(spec, index))
  kRandom,  // one uniformly at random per episode (EvalGoal(spec, rng))
};

struct CellIndex {
  int row = 0;  // i, 0 = top row of the layout
  int col = 0;  // j, 0 = leftmost column
  bool operator==(const CellIndex& other) const = default;
};

// The ASCII grid of a maze world, as read from `layout`.
struct MazeGrid {
  int rows = 0;
  int cols = 0;
  std::vector<CellKind> kinds;  // (rows * cols), row-major, row 0 = top of the file
  std::vector<char> symbols;    // (rows * cols), the character as written
  CellIndex start;              // the one 'S' cell
  struct NamedCell {
    char name = 0;  // the letter written in the grid ('A'..'Z' except 'S' and block letters)
    CellIndex cell;
  };
  std::vector<NamedCell> goal_cells;  // in reading order (row by row, left to right)

  bool InBounds(int row, int col) const { return row >= 0 && row < rows && col >= 0 && col < cols; }
  CellKind At(int row, int col) const { return kinds[static_cast<size_t>(row * cols + col)]; }
  char SymbolAt(int row, int col) const { return symbols[static_cast<size_t>(row * cols + col)]; }
};

// One movable block (one per block cell of the grid). Its box stands on the floor of its cell.
struct BlockSpec {
  char symbol = 0;  // the grid character that declared it
  CellIndex cell;   // the cell it starts in
  bool moves_x = false;
  bool moves_y = false;
  bool moves_z = false;                                      // can fall (into a chasm)
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();       // m; S/2 (x 0.99 if moves_z), h/2
  Eigen::Vector3d initial_center = Eigen::Vector3d::Zero();  // m, world frame, at reset
  double mass = 0.0;                                         // kg, > 0
  double friction = 0.0;                                     // Coulomb coefficient, >= 0
  double damping = 0.0;  // N s/m, viscous, on each of its slide joints, >= 0 (0: the original's)
  // Travel of the slide joints relative to initial_center, m, per axis (x, y, z). An axis the
  // block does not move on has low = high = 0; an unlimited axis has -inf / +inf.
  Eigen::Vector3d travel_low = Eigen::Vector3d::Zero();
  Eigen::Vector3d travel_high = Eigen::Vector3d::Zero();
};

struct RobotSpec {
  std::string urdf_as_written;  // the path in the world file
  std::string urdf;             // resolved path (may not exist yet: CheckWorldFiles reports it)
  int line = 0;                 // 1-based position of the path in the world file, for messages
  int column = 0;
  // Placement relative to the URDF's own reset pose (RobotModel::initial_base_pose, e.g. the
  // ant's torso 0.75 m up): world from root link at reset, before any start noise, is
  //   Translation(base_offset) * RotationZ(base_yaw) * initial_base_pose.
  // base_offset = `robot.position` as written (default 0) + (0, 0, elevation), so a maze robot
  // stands on the start cell's floor at the origin, also in elevated worlds (AntFall: 4 + 0.75).
  Eigen::Vector3d base_offset = Eigen::Vector3d::Zero();  // m, world frame
  double base_yaw = 0.0;                                  // rad, about +z
  // psi(s) of an arm world: the link (or a frame merged by a fixed joint) named `robot.tip`;
  // empty: the first of end_effector, tip, tips_arm, ee_link. tip_line/tip_column locate it.
  std::string tip;
  int tip_line = 0;
  int tip_column = 0;
  // `robot.effort`: overrides of the actuators inferred from the URDF's <limit effort>.
  struct EffortOverride {
    std::string joint;  // empty: every actuator
    double effort = 0;  // N m or N, >= 0 (0 on a named joint: not actuated)
    int line = 0;
    int column = 0;
  };
  std::vector<EffortOverride> effort;
};

struct GoalSamplingSpec {
  GoalSampling kind = GoalSampling::kFreeCells;
  Eigen::VectorXd box_low;              // (goal_dim), kBox
  Eigen::VectorXd box_high;             // (goal_dim), kBox
  std::vector<Eigen::VectorXd> points;  // each (goal_dim), kList
  Eigen::VectorXd mean;                 // (goal_dim), kNormal
  Eigen::VectorXd sigma;                // (goal_dim), kNormal, >= 0
  // kFreeCells with goal_dim 3: the z of every sampled goal, m.
  double z = 0.0;
};

struct EvalGoalsSpec {
  std::vector<Eigen::VectorXd> points;  // each (goal_dim), at least one
  EvalPick pick = EvalPick::kCycle;
};

// Arm worlds: a table plane (Pusher) and a puck on it.
struct TableSpec {
  bool present = false;
  double top_z = 0.0;                                   // m, z of the table surface
  Eigen::Vector2d center = Eigen::Vector2d::Zero();     // m, (x, y)
  Eigen::Vector2d half_size = Eigen::Vector2d::Ones();  // m, (x, y)
  double friction = 0.0;
};

struct PuckSpec {
  bool present = false;
  double radius = 0.0;                                    // m, cylinder
  double half_height = 0.0;                               // m
  double mass = 0.0;                                      // kg
  double friction = 0.0;                                  // against table and tip
  Eigen::Vector2d start_mean = Eigen::Vector2d::Zero();   // m, (x, y) of the centre at reset
  Eigen::Vector2d start_sigma = Eigen::Vector2d::Zero();  // m, per-axis Gaussian noise at reset
  // Centre z at reset: table top + half_height (computed by the loader).
  double start_z = 0.0;
};

// Optional trainer defaults for this task (docs/algorithm.md, "Defaults per task"). A value
// left out of the world file is std::nullopt: the trainer uses its own default. Command-line
// and config-file values override these.
struct AgentDefaults {
  std::optional<int> k;                   // subtask horizon, env steps, >= 1
  std::optional<double> lambda1;          // high-level reachability weight, >= 0
  std::optional<double> lambda2;          // low-level bonus weight, >= 0
  std::optional<bool> high_auto_entropy;  // automatic entropy tuning at the high level
  std::optional<int> start_steps;         // uniform-random env steps at the start, >= 0
  std::optional<int> eval_every;          // env steps between evaluations, >= 1

  // The keys the file gives, as `key = value` pairs named like the agent's config keys (what
  // the trainer applies over its per-world defaults; worlds knows nothing else of the agent).
  std::vector<std::pair<std::string, std::string>> Assignments() const;
};

struct WorldSpec {
  std::string name;         // the file stem, e.g. "AntMaze" (or `name:` if given)
  std::string source_file;  // path the world was loaded from ("" for a string)
  std::string description;  // free text, may be empty
  WorldKind kind = WorldKind::kMaze;

  // ---- Maze geometry (kind == kMaze) ----
  MazeGrid grid;
  double cell_size = 8.0;    // S, m, > 0
  double wall_height = 4.0;  // m, > 0 (default S/2: the original h = 0.5)
  // Height of the platforms, m, >= 0 (default S/2 when the grid has a chasm cell, else 0).
  // Floor of non-chasm cells, walls' base and the robot's base all sit at this height.
  double elevation = 0.0;
  std::vector<BlockSpec> blocks;  // one per block cell, in reading order

  // ---- Robot ----
  RobotSpec robot;

  // ---- Goals ----
  int goal_dim = 2;  // 2 (torso x, y), or 3 (AntFall torso x, y, z; arm tip x, y, z)
  GoalSamplingSpec train_goals;
  StartSampling train_starts = StartSampling::kStartCell;
  EvalGoalsSpec eval_goals;
  Eigen::VectorXd subgoal_low;   // (goal_dim), the high level's relative-subgoal box
  Eigen::VectorXd subgoal_high;  // (goal_dim), > subgoal_low
  double success_radius = 5.0;   // in goal units, > 0
  RewardKind reward = RewardKind::kDense;

  // ---- Episode and physics ----
  int episode_steps = 500;        // control steps, >= 1 (truncation, no early termination)
  double control_period = 0.1;    // s, > 0
  double physics_substep = 0.01;  // s, > 0; control_period is an integer multiple of it
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // m/s^2
  bool contacts = true;                      // false: the robot collides with nothing
  // Gaussian noise added to the robot's (x, y) after each control step (the tip's x, y, z for
  // arm tasks), m; 0 = off.
  double noise_sigma = 0.0;
  // Maze worlds with a floating-base robot: a step on which the base (the torso) is lower than
  // this above the start's floor counts as a fall (HumanoidMaze); m, 0 = falls not counted.
  double fall_height = 0.0;
  int fall_height_line = 0, fall_height_column = 0;  // of its value, for messages

  // ---- Arm worlds (kind == kArm) ----
  TableSpec table;
  PuckSpec puck;

  AgentDefaults agent;

  int substeps() const { return static_cast<int>(control_period / physics_substep + 0.5); }
};

}  // namespace brhpo
