// The world loader: defaults of a minimal file, and the exact message of every check
// (file:line:column: error: field: message, as brhpo::Error formats it).
#include "worlds/loader/world_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/rng.h"
#include "worlds/loader/world_geometry.h"

namespace brhpo {
namespace {

// The message LoadWorldFromString gives for `text` (file name w.yaml).
std::string ErrorOf(const std::string& text) {
  try {
    LoadWorldFromString(text, "w.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A small valid maze: a corridor from S to the goal cell G at (16, 0).
const std::string kGrid = "layout: |\n  #####\n  #S.G#\n  #####\n";

TEST(WorldLoader, MinimalFileGetsTheDocumentedDefaults) {
  const WorldSpec w = LoadWorldFromString(kGrid, "dir/corridor.yaml");
  EXPECT_EQ(w.name, "corridor");
  EXPECT_EQ(w.source_file, "dir/corridor.yaml");
  EXPECT_EQ(w.kind, WorldKind::kMaze);
  EXPECT_EQ(w.grid.rows, 3);
  EXPECT_EQ(w.grid.cols, 5);
  EXPECT_EQ(w.grid.At(1, 3), CellKind::kGoal);
  EXPECT_EQ(w.grid.At(1, 1), CellKind::kStart);
  EXPECT_EQ(w.cell_size, 8.0);
  EXPECT_EQ(w.wall_height, 4.0);
  EXPECT_EQ(w.elevation, 0.0);
  EXPECT_EQ(w.robot.urdf_as_written, "robots/models/ant/ant.urdf");
  EXPECT_EQ(w.robot.base_offset, Eigen::Vector3d::Zero());
  EXPECT_EQ(w.goal_dim, 2);
  EXPECT_EQ(w.train_goals.kind, GoalSampling::kFreeCells);
  EXPECT_EQ(w.train_starts, StartSampling::kStartCell);
  ASSERT_EQ(w.eval_goals.points.size(), 1u);
  EXPECT_EQ(w.eval_goals.points[0], Eigen::Vector2d(16, 0));
  EXPECT_EQ(w.eval_goals.pick, EvalPick::kCycle);
  EXPECT_EQ(w.success_radius, 5.0);
  EXPECT_EQ(w.reward, RewardKind::kDense);
  EXPECT_EQ(w.subgoal_low, Eigen::Vector2d(-10, -10));
  EXPECT_EQ(w.subgoal_high, Eigen::Vector2d(10, 10));
  EXPECT_EQ(w.episode_steps, 500);
  EXPECT_EQ(w.control_period, 0.1);
  EXPECT_EQ(w.physics_substep, 0.01);
  EXPECT_EQ(w.substeps(), 10);
  EXPECT_EQ(w.gravity, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_TRUE(w.contacts);
  EXPECT_EQ(w.noise_sigma, 0.0);
  EXPECT_FALSE(w.agent.k.has_value());
  EXPECT_FALSE(w.agent.lambda1.has_value());
  EXPECT_TRUE(w.agent.Assignments().empty());
}

TEST(WorldLoader, ArmDefaults) {
  const WorldSpec w = LoadWorldFromString(
      "kind: arm\nrobot: robots/models/arm/arm.urdf\n"
      "train_goals: {sample: normal, mean: [0, 0.25, 0], sigma: 0.1}\n"
      "eval_goals: [[0, 0.25, 0]]\n",
      "a.yaml");
  EXPECT_EQ(w.kind, WorldKind::kArm);
  EXPECT_EQ(w.goal_dim, 3);
  EXPECT_EQ(w.reward, RewardKind::kSparse);
  EXPECT_EQ(w.success_radius, 0.25);
  EXPECT_EQ(w.episode_steps, 100);
  EXPECT_EQ(w.subgoal_high, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(w.train_goals.sigma, Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_FALSE(w.table.present);
}

TEST(WorldLoader, ArmRobotTipAndEffortOverrides) {
  const std::string arm =
      "kind: arm\n"
      "train_goals: {sample: normal, mean: [0, 0.25, 0], sigma: 0.1}\n"
      "eval_goals: [[0, 0.25, 0]]\n";
  const WorldSpec w = LoadWorldFromString(
      arm + "robot:\n  urdf: kuka/model.urdf\n  tip: lbr_iiwa_link_7\n  effort: {j1: 50, j7: 0}\n",
      "a.yaml");
  EXPECT_EQ(w.robot.tip, "lbr_iiwa_link_7");
  EXPECT_EQ(w.robot.tip_line, 6);
  ASSERT_EQ(w.robot.effort.size(), 2u);
  EXPECT_EQ(w.robot.effort[0].joint, "j1");
  EXPECT_EQ(w.robot.effort[0].effort, 50.0);
  EXPECT_EQ(w.robot.effort[1].joint, "j7");
  EXPECT_EQ(w.robot.effort[1].effort, 0.0);
  const WorldSpec all =
      LoadWorldFromString(arm + "robot: {urdf: kuka/model.urdf, effort: 100}\n", "a.yaml");
  ASSERT_EQ(all.robot.effort.size(), 1u);
  EXPECT_EQ(all.robot.effort[0].joint, "");
  EXPECT_EQ(ErrorOf(arm + "robot: {urdf: k.urdf, effort: 0}\n"),
            "w.yaml:4:31: error: robot.effort: must be > 0 (the limit of every actuator), got 0");
  EXPECT_EQ(ErrorOf(arm + "robot: {urdf: k.urdf, effort: {j1: -1}}\n"),
            "w.yaml:4:36: error: robot.effort.j1: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(arm + "robot: {urdf: k.urdf, tip: \"\"}\n"),
            "w.yaml:4:28: error: robot.tip: the name is empty");
  EXPECT_EQ(ErrorOf(kGrid + "robot: {urdf: k.urdf, tip: foot}\n"),
            "w.yaml:5:23: error: robot.tip: only for arm worlds (kind is maze)");
}

TEST(WorldLoader, ListLayoutAndExplicitKeys) {
  const WorldSpec w = LoadWorldFromString(
      "name: Custom\ncell_size: 2\nwall_height: 1.5\nrobot: {urdf: r.urdf, position: [1, 2, "
      "0.5], yaw: 0.5}\n"
      "layout: ['###', '#S#', '#.#', '###']\neval_goals: {points: [[0, 2]], pick: random}\n"
      "subgoal_box: {low: [-1, -2], high: [1, 2]}\nreward: sparse\nnoise_sigma: 0.05\n"
      "agent: {k: 5, lambda1: 0.5, lambda2: 3, high_auto_entropy: true, start_steps: 0, "
      "eval_every: 100}\n",
      "/tmp/x.yaml");
  EXPECT_EQ(w.name, "Custom");
  EXPECT_EQ(w.grid.rows, 4);
  EXPECT_EQ(w.cell_size, 2.0);
  EXPECT_EQ(w.wall_height, 1.5);
  EXPECT_EQ(w.robot.base_offset, Eigen::Vector3d(1, 2, 0.5));
  EXPECT_EQ(w.robot.base_yaw, 0.5);
  EXPECT_EQ(w.eval_goals.pick, EvalPick::kRandom);
  EXPECT_EQ(w.subgoal_low, Eigen::Vector2d(-1, -2));
  EXPECT_EQ(w.reward, RewardKind::kSparse);
  EXPECT_EQ(w.noise_sigma, 0.05);
  EXPECT_EQ(w.agent.k, 5);
  EXPECT_EQ(w.agent.lambda1, 0.5);
  EXPECT_EQ(w.agent.lambda2, 3.0);
  EXPECT_EQ(w.agent.high_auto_entropy, true);
  EXPECT_EQ(w.agent.start_steps, 0);
  EXPECT_EQ(w.agent.eval_every, 100);
  // As the trainer applies it: config keys and values, in this order.
  using Pairs = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(w.agent.Assignments(), (Pairs{{"k", "5"},
                                          {"lambda1", "0.5"},
                                          {"lambda2", "3"},
                                          {"high_auto_entropy", "true"},
                                          {"start_steps", "0"},
                                          {"eval_every", "100"}}));
}

// ---- Grid checks ----------------------------------------------------------------------------

TEST(WorldLoaderErrors, RaggedRows) {
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #S.G#\n  ####\n"),
            "w.yaml:4:7: error: layout: ragged rows: row 2 has 4 cells, row 0 has 5");
}

TEST(WorldLoaderErrors, UnknownCharacter) {
  const std::string expected =
      "unknown cell character 'x' (expected '#' wall, '.' free, 'S' start, '~' chasm, a block "
      "letter declared under 'blocks', or a goal letter 'A'-'Z')";
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #S.x#\n  #####\n"),
            "w.yaml:3:6: error: layout: " + expected);
  EXPECT_EQ(ErrorOf("layout: [\"#####\", \"#S.x#\", \"#####\"]\n"),
            "w.yaml:1:23: error: layout: " + expected);
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #S G#\n  #####\n").substr(0, 63),
            "w.yaml:3:5: error: layout: unknown cell character ' ' (a space)");
}

TEST(WorldLoaderErrors, NoStartOrTwoStarts) {
  EXPECT_EQ(ErrorOf("layout: |\n  ####\n  #.G#\n  ####\n"),
            "w.yaml:1:9: error: layout: no start cell 'S'");
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #SGS#\n  #####\n"),
            "w.yaml:3:6: error: layout: a second start cell 'S' (the first is at row 1, column "
            "1); a world has exactly one");
}

TEST(WorldLoaderErrors, DuplicateGoalCellAndEmptyGrid) {
  EXPECT_EQ(ErrorOf("layout: |\n  ######\n  #SG.G#\n  ######\n"),
            "w.yaml:3:7: error: layout: goal cell 'G' appears twice (first at row 1, column 2)");
  EXPECT_EQ(ErrorOf("layout: \"\"\n"), "w.yaml:1:9: error: layout: the grid is empty");
  EXPECT_EQ(ErrorOf("layout: {a: 1}\n"),
            "w.yaml:1:9: error: layout: expected the grid as a block of text (layout: |), got a "
            "mapping");
}

// ---- Goal checks ----------------------------------------------------------------------------

TEST(WorldLoaderErrors, GoalOutsideFreeSpace) {
  EXPECT_EQ(ErrorOf(kGrid + "eval_goals: [[0, -8]]\n"),
            "w.yaml:5:14: error: eval_goals[0]: goal (0, -8) is not in free space (row 0, "
            "column 1 is a wall)");
  EXPECT_EQ(ErrorOf(kGrid + "eval_goals: {points: [[0, 0], [100, 0]]}\n"),
            "w.yaml:5:31: error: eval_goals.points[1]: goal (100, 0) is outside the grid");
  EXPECT_EQ(ErrorOf(kGrid + "train_goals: {sample: list, points: [[8, 0], [16, 3.9]]}\n"
                            "eval_goals: [[8, 0]]\n"),
            "(no error)");
  EXPECT_EQ(ErrorOf(kGrid + "train_goals: {sample: list, points: [[8, 0], [16, 8]]}\n"),
            "w.yaml:5:46: error: train_goals.points[1]: goal (16, 8) is not in free space (row "
            "2, column 3 is a wall)");
  EXPECT_EQ(ErrorOf("elevation: 2\nlayout: |\n  #####\n  #S~G#\n  #####\neval_goals: [[8, 0]]\n"),
            "w.yaml:6:14: error: eval_goals[0]: goal (8, 0) is not in free space (row 1, column "
            "2 is a chasm)");
}

TEST(WorldLoaderErrors, NoFreePathToAnEvaluationGoal) {
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #S#G#\n  #####\n"),
            "w.yaml:3:6: error: layout: no free path from the start cell to goal (16, 0) "
            "(breadth-first search over cells)");
  EXPECT_EQ(ErrorOf("layout: |\n  ######\n  #S.#.#\n  ######\neval_goals: [[8, 0], [24, 1]]\n"),
            "w.yaml:5:22: error: eval_goals[1]: no free path from the start cell to goal (24, 1) "
            "(breadth-first search over cells)");
  // A chasm no block can fall into cuts the path; one a block can reach is bridged.
  const std::string pit = "layout: |\n  #####\n  #S~G#\n  #####\n";
  EXPECT_EQ(ErrorOf(pit),
            "w.yaml:3:6: error: layout: no free path from the start cell to goal "
            "(16, 0) (breadth-first search over cells)");
  EXPECT_EQ(ErrorOf("layout: |\n  ######\n  #SB~G#\n  ######\nblocks: {B: {axes: xz}}\n"),
            "(no error)");
}

TEST(WorldLoaderErrors, GoalNamesAndDimensions) {
  EXPECT_EQ(ErrorOf(kGrid + "eval_goals: [Q]\n"),
            "w.yaml:5:14: error: eval_goals[0]: 'Q' is not a goal cell of the layout (goal "
            "cells: 'G')");
  EXPECT_EQ(ErrorOf(kGrid + "eval_goals: [[0, 0, 1]]\n"),
            "w.yaml:5:14: error: eval_goals[0]: expected a list of 2 numbers, got a list of 3");
  EXPECT_EQ(ErrorOf(kGrid + "goal_dim: 3\neval_goals: [G]\ntrain_goals: {sample: free, z: 1}\n"),
            "w.yaml:6:14: error: eval_goals[0]: a goal cell gives (x, y) only; write [x, y, z] "
            "since goal_dim is 3");
  EXPECT_EQ(ErrorOf("layout: |\n  ###\n  #S#\n  ###\n"),
            "w.yaml:1:1: error: eval_goals: missing key 'eval_goals' (or mark goal cells 'A'-'Z' "
            "in the layout)");
  EXPECT_EQ(ErrorOf(kGrid + "eval_goals: {points: [G], draw: 3}\n"),
            "w.yaml:5:13: error: eval_goals: give either 'points' or 'draw' (with 'seed')");
}

TEST(WorldLoaderErrors, TrainingGoalSampling) {
  EXPECT_EQ(ErrorOf(kGrid + "train_goals: {sample: box, low: [-4, -4], high: [20, 4], points: "
                            "[]}\n"),
            "w.yaml:5:58: error: train_goals.points: not used with 'sample: box'");
  EXPECT_EQ(ErrorOf(kGrid + "train_goals: {sample: box, low: [-4, 12], high: [20, 20]}\n"),
            "w.yaml:5:14: error: train_goals: the box (-4, 12) to (20, 20) holds no free space");
  EXPECT_EQ(ErrorOf(kGrid + "train_goals: {sample: box, low: [4, 0], high: [4, 1]}\n"),
            "w.yaml:5:47: error: train_goals.high: must be > low on every axis, got low (4, 0) "
            "and high (4, 1)");
  EXPECT_EQ(ErrorOf(kGrid + "train_goals: {sample: boxes}\n"),
            "w.yaml:5:23: error: train_goals.sample: expected one of 'free', 'box', 'list', "
            "'normal', got 'boxes' (did you mean 'box'?)");
  EXPECT_EQ(ErrorOf(kGrid + "train_goals: {sample: list}\n"),
            "w.yaml:5:14: error: train_goals: 'sample: list' needs 'points'");
}

TEST(WorldLoader, TrainingStarts) {
  EXPECT_EQ(LoadWorldFromString(kGrid + "train_starts: free\n", "w.yaml").train_starts,
            StartSampling::kFreeCells);
  EXPECT_EQ(LoadWorldFromString(kGrid + "train_starts: start\n", "w.yaml").train_starts,
            StartSampling::kStartCell);
  EXPECT_EQ(ErrorOf(kGrid + "train_starts: anywhere\n"),
            "w.yaml:5:15: error: train_starts: expected one of 'start', 'free', got 'anywhere'");
  EXPECT_EQ(ErrorOf(kGrid + "train_starts: fre\n"),
            "w.yaml:5:15: error: train_starts: expected one of 'start', 'free', got 'fre' (did "
            "you mean 'free'?)");
  EXPECT_EQ(ErrorOf("kind: arm\nrobot: robots/models/arm/arm.urdf\ntrain_goals: {sample: list, "
                    "points: [[0, 0, 0]]}\ntrain_starts: free\n"),
            "w.yaml:4:1: error: train_starts: only for maze worlds (kind is arm)");
}

// ---- Block checks ---------------------------------------------------------------------------

TEST(WorldLoaderErrors, BlockThatCannotMove) {
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #SBG#\n  #####\nblocks:\n  B: {axes: y}\n"),
            "w.yaml:3:5: error: blocks.B: block 'B' at row 1, column 2 cannot move: walls or the "
            "grid's edge on both sides along every axis it slides on (axes: y)");
  EXPECT_EQ(ErrorOf("elevation: 2\nlayout: |\n  #####\n  #SBG#\n  #~###\n  #####\n"
                    "blocks:\n  B: {axes: z}\n"),
            "w.yaml:4:5: error: blocks.B: block 'B' at row 1, column 2 cannot move: it slides "
            "only in z and stands on floor");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  B: {axes: \"\"}\n"),
            "w.yaml:6:13: error: blocks.B.axes: block cannot move: no axis given");
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #SBG#\n  #####\nblocks:\n  B: {axes: x, travel: {x: "
                    "[0, 0]}}\n"),
            "w.yaml:6:28: error: blocks.B.travel.x: expected low <= 0 <= high and low < high, "
            "got [0, 0]");
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #SBG#\n  #####\nblocks:\n  B: {axes: xz}\n"),
            "w.yaml:6:3: error: blocks.B: the block moves in z but the world has no chasm to "
            "fall into (elevation is 0)");
}

TEST(WorldLoaderErrors, BlockDeclarations) {
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  C: {axes: x}\n"),
            "w.yaml:6:3: error: blocks.C: block 'C' does not appear in the layout");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  C: {axes: x, mas: 2}\n"),
            "w.yaml:6:16: error: blocks.C.mas: unknown key (did you mean 'mass'?)");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  bb: {axes: x}\n"),
            "w.yaml:6:3: error: blocks.bb: a block is named by one upper-case letter other than "
            "'S', got 'bb'");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  C: {axes: xw}\n"),
            "w.yaml:6:13: error: blocks.C.axes: expected letters from 'x', 'y', 'z', got 'xw'");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  C: {axes: y, travel: {x: unlimited}}\n"),
            "w.yaml:6:25: error: blocks.C.travel.x: the block does not move in x (axes: y)");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  C: {axes: y, mass: 0}\n"),
            "w.yaml:6:22: error: blocks.C.mass: must be > 0, got 0");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  C: {axes: y, damping: -1}\n"),
            "w.yaml:6:25: error: blocks.C.damping: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(kGrid + "blocks:\n  C: {axes: y, damping: fast}\n").substr(0, 46),
            "w.yaml:6:25: error: blocks.C.damping: expected");
}

// A block's physical keys and their defaults (worlds/README.md, "Blocks").
TEST(WorldLoader, BlockMassFrictionAndDamping) {
  const std::string grid = "layout: |\n  #####\n  #SBG#\n  #####\nblocks:\n";
  const WorldSpec plain = LoadWorldFromString(grid + "  B: {axes: x}\n", "w.yaml");
  ASSERT_EQ(plain.blocks.size(), 1u);
  EXPECT_EQ(plain.blocks[0].mass, 0.5);
  EXPECT_EQ(plain.blocks[0].friction, 0.1);
  EXPECT_EQ(plain.blocks[0].damping, 0.0);  // the original's undamped slides
  const WorldSpec set = LoadWorldFromString(
      grid + "  B: {axes: x, mass: 2, friction: 0.3, damping: 1.5}\n", "w.yaml");
  ASSERT_EQ(set.blocks.size(), 1u);
  EXPECT_EQ(set.blocks[0].mass, 2.0);
  EXPECT_EQ(set.blocks[0].friction, 0.3);
  EXPECT_EQ(set.blocks[0].damping, 1.5);
}

// ---- Keys, types, ranges --------------------------------------------------------------------

TEST(WorldLoaderErrors, UnknownKeysWithDidYouMean) {
  EXPECT_EQ(ErrorOf("cell_sise: 4\n" + kGrid),
            "w.yaml:1:1: error: cell_sise: unknown key (did you mean 'cell_size'?)");
  EXPECT_EQ(ErrorOf(kGrid + "agent: {k: 10, lamda1: 2}\n"),
            "w.yaml:5:16: error: agent.lamda1: unknown key (did you mean 'lambda1'?)");
  EXPECT_EQ(ErrorOf(kGrid + "robot: {urdf: a.urdf, pos: [0, 0, 0]}\n").substr(0, 50),
            "w.yaml:5:23: error: robot.pos: unknown key (expect");
  EXPECT_EQ(ErrorOf(kGrid + "zzz_qq: 1\n").substr(0, 60),
            "w.yaml:5:1: error: zzz_qq: unknown key (expected one of 'nam");
}

TEST(WorldLoaderErrors, DuplicateKey) {
  EXPECT_EQ(ErrorOf("cell_size: 4\ncell_size: 8\n" + kGrid),
            "w.yaml:2:1: error: cell_size: duplicate key");
}

TEST(WorldLoaderErrors, WrongTypes) {
  EXPECT_EQ(ErrorOf("cell_size: big\n" + kGrid),
            "w.yaml:1:12: error: cell_size: expected a number, got 'big'");
  EXPECT_EQ(ErrorOf("cell_size: [8]\n" + kGrid),
            "w.yaml:1:12: error: cell_size: expected a number, got a list");
  EXPECT_EQ(ErrorOf("contacts: yes\n" + kGrid),
            "w.yaml:1:11: error: contacts: expected true or false, got 'yes'");
  EXPECT_EQ(ErrorOf("episode_steps: 10.5\n" + kGrid),
            "w.yaml:1:16: error: episode_steps: expected a whole number, got '10.5'");
  EXPECT_EQ(ErrorOf("gravity: [0, -9.81]\n" + kGrid),
            "w.yaml:1:10: error: gravity: expected a list of 3 numbers, got a list of 2");
  EXPECT_EQ(ErrorOf("reward: dens\n" + kGrid),
            "w.yaml:1:9: error: reward: expected one of 'dense', 'sparse', got 'dens' (did you "
            "mean 'dense'?)");
  EXPECT_EQ(ErrorOf("agent: 3\n" + kGrid),
            "w.yaml:1:8: error: agent: expected a mapping of keys, got '3'");
  EXPECT_EQ(ErrorOf("name: [a]\n" + kGrid), "w.yaml:1:7: error: name: expected text, got a list");
  EXPECT_EQ(ErrorOf("- 1\n- 2\n"), "w.yaml:1:1: error: expected a mapping of keys, got a list");
}

TEST(WorldLoaderErrors, OutOfRangeValues) {
  EXPECT_EQ(ErrorOf("cell_size: -2\n" + kGrid),
            "w.yaml:1:12: error: cell_size: must be > 0, got -2");
  EXPECT_EQ(ErrorOf("episode_steps: 0\n" + kGrid),
            "w.yaml:1:16: error: episode_steps: must be >= 1, got 0");
  EXPECT_EQ(ErrorOf("goal_dim: 4\n" + kGrid),
            "w.yaml:1:11: error: goal_dim: must be 2 or 3, got 4");
  EXPECT_EQ(ErrorOf("noise_sigma: -0.1\n" + kGrid),
            "w.yaml:1:14: error: noise_sigma: must be >= 0, got -0.1");
  EXPECT_EQ(ErrorOf("success_radius: 0\n" + kGrid),
            "w.yaml:1:17: error: success_radius: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("subgoal_box: {low: [0, 0], high: [1, 0]}\n" + kGrid),
            "w.yaml:1:34: error: subgoal_box.high: must be > low on every axis, got low (0, 0) "
            "and high (1, 0)");
  EXPECT_EQ(ErrorOf("agent: {k: 0}\n" + kGrid), "w.yaml:1:12: error: agent.k: must be >= 1, got 0");
  EXPECT_EQ(ErrorOf("elevation: 0\nlayout: |\n  #####\n  #S~G#\n  #####\n"),
            "w.yaml:1:12: error: elevation: must be > 0 when the layout has a chasm '~', got 0");
}

TEST(WorldLoaderErrors, PhysicsSubstepMustDivideTheControlPeriod) {
  EXPECT_EQ(ErrorOf("control_period: 0.1\nphysics_substep: 0.03\n" + kGrid),
            "w.yaml:2:18: error: physics_substep: control_period 0.1 s must be a whole multiple "
            "of physics_substep 0.03 s");
  EXPECT_EQ(ErrorOf("control_period: 0.005\n" + kGrid),
            "w.yaml:1:17: error: control_period: control_period 0.005 s must be a whole multiple "
            "of physics_substep 0.01 s");
}

TEST(WorldLoaderErrors, FileLevelProblems) {
  EXPECT_EQ(ErrorOf("layout: [\n"),
            "w.yaml:2:1: error: not valid YAML: end of sequence flow not found");
  EXPECT_EQ(ErrorOf(""),
            "w.yaml:1:1: error: the world file is empty (a maze needs at least 'layout')");
  EXPECT_EQ(ErrorOf("cell_size: 4\n"),
            "w.yaml:1:1: error: layout: missing key 'layout' (the maze grid; or set kind: arm)");
  EXPECT_EQ(ErrorOf("kind: arm\nlayout: |\n  #\n"),
            "w.yaml:2:1: error: layout: only for maze worlds (kind is arm)");
  EXPECT_EQ(ErrorOf(kGrid + "puck: {start: [0, 0]}\n"),
            "w.yaml:5:1: error: puck: only for arm worlds (kind is maze)");
  EXPECT_EQ(ErrorOf("kind: arm\neval_goals: [[0, 0, 0]]\n"),
            "w.yaml:1:1: error: robot: missing key 'robot' (an arm world names its URDF)");
  EXPECT_EQ(ErrorOf("kind: robot\n"),
            "w.yaml:1:7: error: kind: expected one of 'maze', 'arm', got 'robot'");
  try {
    LoadWorld("/nonexistent/dir/w.yaml");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/w.yaml: error: cannot read the world file");
  }
}

// The arm worlds' keys and a few forms of the shared ones.
const std::string kArm = "kind: arm\nrobot: r.urdf\n";
const std::string kArmGoals =
    "train_goals: {sample: normal, mean: [0, 0, 0], sigma: 0.1}\neval_goals: [[0, 0, 0]]\n";

TEST(WorldLoaderErrors, BlockKeys) {
  EXPECT_EQ(ErrorOf(kGrid + "blocks: 3\n"),
            "w.yaml:5:9: error: blocks: expected a mapping of block letters");
  EXPECT_EQ(ErrorOf(kGrid + "blocks: {G: {mass: 1}}\n"),
            "w.yaml:5:10: error: blocks.G: missing key 'axes' (the axes it slides on, e.g. xy)");
  EXPECT_EQ(ErrorOf(kGrid + "blocks: {G: {axes: xx}}\n"),
            "w.yaml:5:20: error: blocks.G.axes: axis 'x' given twice in 'xx'");
  EXPECT_EQ(ErrorOf(kGrid + "blocks: {G: {axes: x, shrink: 1.5}}\n"),
            "w.yaml:5:31: error: blocks.G.shrink: must be in (0, 1], got 1.5");
  EXPECT_EQ(ErrorOf(kGrid + "blocks: {G: {axes: x, travel: {x: 3}}}\n"),
            "w.yaml:5:35: error: blocks.G.travel.x: expected [low, high] in m or 'unlimited', "
            "got '3'");
  const std::string elevated =
      "cell_size: 8\nelevation: 4\nlayout: |\n  ####\n  #S.#\n  #.B#\n  #~~#\n  #G.#\n  ####\n";
  EXPECT_EQ(ErrorOf(elevated + "blocks: {B: {axes: yz, travel: {z: unlimited}}}\n"),
            "w.yaml:10:36: error: blocks.B.travel.z: z travel must be limited: [low, high] with "
            "low < 0");
}

TEST(WorldLoaderErrors, GoalListForms) {
  EXPECT_EQ(ErrorOf(kGrid + "eval_goals: []\n"),
            "w.yaml:5:13: error: eval_goals: expected a non-empty list of points, got a list");
  EXPECT_EQ(ErrorOf(kGrid + "eval_goals: {points: 3}\n"),
            "w.yaml:5:22: error: eval_goals.points: expected a non-empty list of points, got '3'");
  EXPECT_EQ(ErrorOf("eval_goals: {points: [G], seed: 3}\n" + kGrid),
            "w.yaml:1:27: error: eval_goals.seed: only with 'draw'");
  EXPECT_EQ(ErrorOf("eval_goals: {draw: 0, seed: 1}\n" + kGrid),
            "w.yaml:1:20: error: eval_goals.draw: must be in [1, 100000], got 0");
  EXPECT_EQ(ErrorOf("eval_goals: {draw: 3}\n" + kGrid),
            "w.yaml:1:13: error: eval_goals: 'draw' needs 'seed'");
  EXPECT_EQ(ErrorOf("eval_goals: {draw: 3, seed: -1}\n" + kGrid),
            "w.yaml:1:29: error: eval_goals.seed: must be >= 0");
  EXPECT_EQ(ErrorOf("train_goals: {low: [0, 0]}\n" + kGrid),
            "w.yaml:1:14: error: train_goals: missing key 'sample' (free, box, list or normal)");
  EXPECT_EQ(ErrorOf("train_goals: {sample: free, z: 1}\n" + kGrid),
            "w.yaml:1:29: error: train_goals.z: only for 3-D goals (goal_dim is 2)");
  EXPECT_EQ(ErrorOf("goal_dim: 3\neval_goals: [[16, 0, 0]]\n" + kGrid),
            "w.yaml:1:1: error: train_goals: missing key 'train_goals' (3-D goals need 'sample: "
            "free' with 'z', a box or a list)");
  EXPECT_EQ(ErrorOf("goal_dim: 3\ntrain_goals: free\neval_goals: [[16, 0, 0]]\n" + kGrid),
            "w.yaml:2:14: error: train_goals: 3-D goals need 'z' with 'sample: free'");
}

TEST(WorldLoaderErrors, RobotAndSubgoalBox) {
  EXPECT_EQ(ErrorOf("robot: {position: [0, 0, 0]}\n" + kGrid),
            "w.yaml:1:8: error: robot: missing key 'urdf' (the robot's URDF path)");
  EXPECT_EQ(ErrorOf("robot: ''\n" + kGrid),
            "w.yaml:1:8: error: robot.urdf: the URDF path is empty");
  EXPECT_EQ(ErrorOf("subgoal_box: {low: [-1, -1]}\n" + kGrid),
            "w.yaml:1:14: error: subgoal_box: expected a half-width or both 'low' and 'high'");
  EXPECT_EQ(ErrorOf("[a]: 1\n" + kGrid), "w.yaml:1:1: error: keys must be plain words");
}

TEST(WorldLoaderErrors, ArmWorldKeys) {
  EXPECT_EQ(ErrorOf(kArm + kArmGoals + "puck: {start: [0, 0]}\n"),
            "w.yaml:5:1: error: puck: a puck needs a table (add 'table:')");
  EXPECT_EQ(ErrorOf(kArm + kArmGoals + "table: {top_z: 0}\npuck: {radius: 0.1}\n"),
            "w.yaml:6:7: error: puck: missing key 'start' ([x, y])");
  EXPECT_EQ(ErrorOf(kArm + "train_goals: {sample: normal, mean: [0, 0, 0], sigma: 0.1}\n"
                           "eval_goals: [G]\n"),
            "w.yaml:4:14: error: eval_goals[0]: expected a point [x, y, z], got 'G'");
  EXPECT_EQ(ErrorOf(kArm + "train_goals: {sample: free}\neval_goals: [[0, 0, 0]]\n"),
            "w.yaml:3:23: error: train_goals.sample: 'free' needs a maze grid");
  EXPECT_EQ(ErrorOf(kArm + "train_goals: free\neval_goals: [[0, 0, 0]]\n"),
            "w.yaml:3:14: error: train_goals: 'free' needs a maze grid");
}

// Regression: the robot key once rebound a YAML::Node handle with operator=, which overwrote the
// document's root node with the robot's, so later errors located at the file were reported at
// the robot's URDF path instead.
TEST(WorldLoaderErrors, ErrorsAtTheFileStayThereAfterTheRobotKey) {
  EXPECT_EQ(ErrorOf(kArm + "eval_goals: [[0, 0, 0]]\n"),
            "w.yaml:1:1: error: train_goals: missing key 'train_goals' (arm worlds need one)");
  EXPECT_EQ(ErrorOf("robot: {urdf: r.urdf}\nlayout: |\n  ###\n  #S#\n  ###\n"),
            "w.yaml:1:1: error: eval_goals: missing key 'eval_goals' (or mark goal cells 'A'-'Z' "
            "in the layout)");
  // The loaded world is intact too.
  const WorldSpec w = LoadWorldFromString("robot: r.urdf\n" + kGrid, "w.yaml");
  EXPECT_EQ(w.robot.urdf_as_written, "r.urdf");
  EXPECT_EQ(w.grid.cols, 5);
}

TEST(WorldLoaderErrors, InvisibleCharactersAreNamed) {
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #S\tG#\n  #####\n").substr(0, 64),
            "w.yaml:3:5: error: layout: unknown cell character '\\t' (a tab) (");
  EXPECT_EQ(ErrorOf("layout: |\n  #####\n  #S\xc3\xa9G#\n  #####\n").substr(0, 61),
            "w.yaml:3:5: error: layout: unknown cell character byte 0xC3 (");
}

// Mutated shipped files (characters deleted, inserted, lines swapped) give a brhpo::Error or a
// valid world: never another exception, never a crash.
TEST(WorldLoaderErrors, MutatedFilesNeverCrash) {
  Rng rng(2024);
  const std::string alphabet = "#.S~GB :-[]{},\n0123456789xyz";
  int errors = 0, loaded = 0;
  for (const std::string& file : ShippedWorldFiles()) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string original = text.str();
    for (int n = 0; n < 150; ++n) {
      std::string s = original;
      const int edits = 1 + static_cast<int>(rng.UniformInt(3));
      for (int e = 0; e < edits; ++e) {
        const size_t at = static_cast<size_t>(rng.UniformInt(s.size()));
        switch (rng.UniformInt(3)) {
          case 0:
            s.erase(at, 1);
            break;
          case 1:
            s.insert(at, 1, alphabet[rng.UniformInt(alphabet.size())]);
            break;
          default:
            s[at] = alphabet[rng.UniformInt(alphabet.size())];
        }
      }
      try {
        LoadWorldFromString(s, "m.yaml");
        ++loaded;
      } catch (const Error& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind("m.yaml", 0), 0u) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not a brhpo::Error: " << e.what() << "\n" << s;
      }
    }
  }
  EXPECT_GT(errors, 100);
  EXPECT_GT(loaded, 10);
}

// ---- Robot files, names, search path ------------------------------------------------------

TEST(WorldLoader, RobotPathsResolveAgainstTheWorldFolderFirst) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("brhpo_worlds_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir / "bots");
  std::ofstream(dir / "bots" / "r.urdf") << "<robot name='r'/>\n";
  std::ofstream(dir / "w.yaml") << "robot: bots/r.urdf\n" << kGrid;
  std::ofstream(dir / "missing.yaml") << "robot: {urdf: bots/none.urdf}\n" << kGrid;

  const WorldSpec w = LoadWorld((dir / "w.yaml").string());
  EXPECT_EQ(w.robot.urdf, (dir / "bots" / "r.urdf").string());
  EXPECT_TRUE(CheckWorldFiles(w).empty());

  // A missing URDF does not fail the parse; CheckWorldFiles reports it at its position.
  const WorldSpec m = LoadWorld((dir / "missing.yaml").string());
  const std::vector<Error> errors = CheckWorldFiles(m);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(std::string(errors[0].what()),
            (dir / "missing.yaml").string() +
                ":1:15: error: robot.urdf: robot file not found: 'bots/none.urdf' (resolved to '" +
                SourceRoot() + "/bots/none.urdf')");
  std::filesystem::remove_all(dir);
}

TEST(WorldLoader, UnknownShippedNameSuggestsTheClosest) {
  try {
    LoadWorldByName("AntMase");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "error: no shipped world named 'AntMase' (did you mean 'AntMaze'?); shipped "
                 "worlds: AntBigMaze, AntFall, AntMaze, AntMazeSmall, AntPush, HumanoidMaze, "
                 "PointMaze, Pusher, Reacher3D");
  }
  EXPECT_EQ(LoadWorldByNameOrPath("AntMaze").name, "AntMaze");
  EXPECT_EQ(LoadWorldByNameOrPath(std::string(BRHPO_SOURCE_DIR) + "/worlds/AntPush.yaml").name,
            "AntPush");
}

TEST(WorldLoader, WorldsDirHonoursTheEnvironmentVariable) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("brhpo_worlds_env_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "Tiny.yaml") << kGrid;
  ::setenv("BRHPO_WORLDS_DIR", dir.c_str(), 1);
  EXPECT_EQ(WorldsDir(), dir.string());
  EXPECT_EQ(ShippedWorldFiles().size(), 1u);
  EXPECT_EQ(LoadWorldByName("Tiny").eval_goals.points[0], Eigen::Vector2d(16, 0));
  ::unsetenv("BRHPO_WORLDS_DIR");
  EXPECT_EQ(WorldsDir(), std::string(BRHPO_SOURCE_DIR) + "/worlds");
  std::filesystem::remove_all(dir);
}

// The README's examples are real: every ```yaml block of worlds/README.md loads.
TEST(WorldLoader, ReadmeExamplesLoad) {
  std::ifstream in(std::string(BRHPO_SOURCE_DIR) + "/worlds/README.md");
  ASSERT_TRUE(in) << "worlds/README.md not found";
  std::string line, block;
  bool inside = false;
  int blocks = 0;
  while (std::getline(in, line)) {
    if (!inside && line == "```yaml") {
      inside = true;
      block.clear();
    } else if (inside && line == "```") {
      inside = false;
      ++blocks;
      SCOPED_TRACE(block);
      const WorldSpec w = LoadWorldFromString(block, "README.md");
      const bool arm = block.find("\nkind: arm\n") != std::string::npos;
      EXPECT_EQ(w.kind, arm ? WorldKind::kArm : WorldKind::kMaze);
    } else if (inside) {
      block += line + "\n";
    }
  }
  EXPECT_EQ(blocks, 3);
}

}  // namespace
}  // namespace brhpo

namespace brhpo {
namespace {
// Absurd scales are refused where they are written.
TEST(WorldLoaderErrors, AbsurdCellSize) {
  EXPECT_EQ(ErrorOf(kGrid + "cell_size: 1e6\n"),
            "w.yaml:5:12: error: cell_size: cell_size 1e+06 m is beyond 1000 m");
  EXPECT_NO_THROW(LoadWorldFromString(kGrid + "cell_size: 1000\n", "w.yaml"));
}
}  // namespace
}  // namespace brhpo
