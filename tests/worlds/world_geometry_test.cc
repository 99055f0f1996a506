// worlds/loader/world_geometry.h on small inline worlds.
#include "worlds/loader/world_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <set>
#include <utility>

#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

WorldSpec Load(const std::string& text) { return LoadWorldFromString(text, "t.yaml"); }

// AntMaze's grid at S = 8 (docs/tasks.md, "The original mazes").
const char* kU = R"(layout: |
  #####
  #S..#
  ###.#
  #G..#
  #####
)";

TEST(WorldGeometry, CellCentreConventionOfTheOriginalMazes) {
  const WorldSpec w = Load(kU);
  EXPECT_EQ(w.grid.start, (CellIndex{1, 1}));
  // x = (j - j_start) * S, y = (i - i_start) * S, y grows down the file.
  EXPECT_EQ(CellCenter(w, {1, 1}), Eigen::Vector2d(0, 0));
  EXPECT_EQ(CellCenter(w, {0, 0}), Eigen::Vector2d(-8, -8));
  EXPECT_EQ(CellCenter(w, {1, 3}), Eigen::Vector2d(16, 0));
  EXPECT_EQ(CellCenter(w, {3, 1}), Eigen::Vector2d(0, 16));
  EXPECT_EQ(CellCenter(w, {4, 4}), Eigen::Vector2d(24, 24));
  // The G cell centre is AntMaze's goal; a layout-only world evaluates on it.
  ASSERT_EQ(w.eval_goals.points.size(), 1u);
  EXPECT_EQ(w.eval_goals.points[0], Eigen::Vector2d(0, 16));
}

TEST(WorldGeometry, CellAtIsTheInverseAndCellsAreHalfOpen) {
  const WorldSpec w = Load(kU);
  for (int i = 0; i < w.grid.rows; ++i) {
    for (int j = 0; j < w.grid.cols; ++j) {
      const Eigen::Vector2d c = CellCenter(w, {i, j});
      EXPECT_EQ(CellAt(w, c.x(), c.y()), (CellIndex{i, j}));
      EXPECT_EQ(CellAt(w, c.x() - 3.999, c.y() + 3.999), (CellIndex{i, j}));
    }
  }
  EXPECT_EQ(CellAt(w, -4.0, -4.0), (CellIndex{1, 1}));  // lower edge belongs to the cell
  EXPECT_EQ(CellAt(w, 4.0, 0.0), (CellIndex{1, 2}));    // upper edge to the next
  EXPECT_FALSE(CellAt(w, -12.01, 0).has_value());
  EXPECT_FALSE(CellAt(w, 0, 28.0).has_value());
  EXPECT_FALSE(CellAt(w, std::nan(""), 0).has_value());
}

TEST(WorldGeometry, IsFreeMatchesTheUShape) {
  const WorldSpec w = Load(kU);
  EXPECT_TRUE(IsFree(w, 0, 0));
  EXPECT_TRUE(IsFree(w, 16, 8));  // the connecting cell
  EXPECT_TRUE(IsFree(w, 0, 16));  // the goal cell
  EXPECT_FALSE(IsFree(w, 0, 8));  // the inner wall
  EXPECT_FALSE(IsFree(w, 11.9, 11.9));
  EXPECT_TRUE(IsFree(w, 12.0, 11.9));
  EXPECT_FALSE(IsFree(w, -8, 0));   // outer wall
  EXPECT_FALSE(IsFree(w, 100, 0));  // outside the grid
}

TEST(WorldGeometry, WallBoxesFollowTheOriginalConstruction) {
  const WorldSpec w = Load(kU);
  const std::vector<StaticBox> boxes = StaticBoxes(w);
  EXPECT_EQ(boxes.size(), 18u);  // 25 cells, 7 free
  for (const StaticBox& b : boxes) {
    EXPECT_EQ(b.kind, StaticBox::Kind::kWall);
    EXPECT_EQ(b.half_size, Eigen::Vector3d(4, 4, 2));  // (S/2, S/2, h*S/2), h = 0.5
    EXPECT_EQ(b.center.z(), 2.0);
    EXPECT_EQ(w.grid.At(b.cell.row, b.cell.col), CellKind::kWall);
    EXPECT_EQ(b.center.head<2>(), CellCenter(w, b.cell));
  }
  EXPECT_EQ(boxes.front().center, Eigen::Vector3d(-8, -8, 2));
}

// AntFall's construction (docs/tasks.md, "The original mazes"): platforms under every non-chasm
// cell, walls on top of them, the block centred at (8, 8, 6) with half-size (3.96, 3.96, 2).
TEST(WorldGeometry, ElevatedWorldPlatformsWallsAndBlock) {
  const WorldSpec w = LoadWorldByName("AntFall");
  EXPECT_EQ(w.elevation, 4.0);
  EXPECT_EQ(w.robot.base_offset, Eigen::Vector3d(0, 0, 4));
  const std::vector<StaticBox> boxes = StaticBoxes(w);
  int walls = 0, platforms = 0;
  for (const StaticBox& b : boxes) {
    if (b.kind == StaticBox::Kind::kWall) {
      ++walls;
      EXPECT_EQ(b.center.z(), 6.0);
      EXPECT_EQ(b.half_size.z(), 2.0);
    } else {
      ++platforms;
      EXPECT_EQ(b.center.z(), 2.0);
      EXPECT_EQ(b.half_size, Eigen::Vector3d(4, 4, 2));
      EXPECT_NE(w.grid.At(b.cell.row, b.cell.col), CellKind::kChasm);
    }
  }
  EXPECT_EQ(walls, 16);
  EXPECT_EQ(platforms, 22);  // 24 cells minus the 2 chasm cells
  ASSERT_EQ(w.blocks.size(), 1u);
  const BlockSpec& b = w.blocks[0];
  EXPECT_EQ(b.cell, (CellIndex{2, 2}));
  EXPECT_EQ(b.initial_center, Eigen::Vector3d(8, 8, 6));
  EXPECT_DOUBLE_EQ(b.half_size.x(), 3.96);
  EXPECT_DOUBLE_EQ(b.half_size.y(), 3.96);
  EXPECT_EQ(b.half_size.z(), 2.0);
  EXPECT_FALSE(b.moves_x);
  EXPECT_TRUE(b.moves_y);
  EXPECT_TRUE(b.moves_z);
  EXPECT_EQ(b.damping, 0.0);  // undamped: a shove glides it over the chasm, as in the original
  EXPECT_EQ(b.travel_low, Eigen::Vector3d(0, -8, -4));
  EXPECT_EQ(b.travel_high, Eigen::Vector3d(0, 8, 0));
  EXPECT_EQ(BlockInitialBox(b).center, b.initial_center);
  EXPECT_FALSE(IsFree(w, 0, 16));  // the chasm
  EXPECT_TRUE(IsFree(w, 0, 27));
}

// `brhpo subtasks` names where episodes ended by cell: AntFall's far corner, its goal cell, the
// chasm's floor, the block's cell, the start, and a point off the grid.
TEST(WorldGeometry, DescribePlaceNamesTheCellItsCentreAndItsKind) {
  const WorldSpec w = LoadWorldByName("AntFall");
  EXPECT_EQ(DescribePlace(w, 10.7, 27.4), "cell (4, 2) at (8, 24): free");
  EXPECT_EQ(DescribePlace(w, 0.5, 26.0), "cell (4, 1) at (0, 24): goal");
  EXPECT_EQ(DescribePlace(w, -2.0, 14.0), "cell (3, 1) at (0, 16): chasm");
  EXPECT_EQ(DescribePlace(w, 8.0, 8.0), "cell (2, 2) at (8, 8): block");
  EXPECT_EQ(DescribePlace(w, 0.0, 0.0), "cell (1, 1) at (0, 0): start");
  EXPECT_EQ(DescribePlace(w, -8.0, 0.0), "cell (1, 0) at (-8, 0): wall");
  EXPECT_EQ(DescribePlace(w, 100.0, 0.0), "outside the grid");
  EXPECT_EQ(DescribePlace(w, std::nan(""), 0.0), "outside the grid");
  EXPECT_STREQ(CellKindName(CellKind::kChasm), "chasm");
}

TEST(WorldGeometry, PushBlockSlidesUnlimitedInXAndY) {
  const WorldSpec w = LoadWorldByName("AntPush");
  ASSERT_EQ(w.blocks.size(), 1u);
  const BlockSpec& b = w.blocks[0];
  EXPECT_EQ(b.initial_center, Eigen::Vector3d(0, 8, 2));
  EXPECT_EQ(b.half_size, Eigen::Vector3d(4, 4, 2));
  EXPECT_TRUE(std::isinf(b.travel_low.x()) && b.travel_low.x() < 0);
  EXPECT_TRUE(std::isinf(b.travel_high.y()) && b.travel_high.y() > 0);
  EXPECT_EQ(b.travel_low.z(), 0.0);
  EXPECT_EQ(b.travel_high.z(), 0.0);
}

TEST(WorldGeometry, SamplingIsDeterministicPerRngState) {
  const WorldSpec w = LoadWorldByName("AntBigMaze");
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd ga = SampleTrainingGoal(w, a);
    EXPECT_EQ(ga, SampleTrainingGoal(w, b));
    differs |= ga != SampleTrainingGoal(w, c);
  }
  EXPECT_TRUE(differs);
}

TEST(WorldGeometry, TrainingStartsAreFloorCellCentres) {
  // The start cell by default, without a draw; with `free`, every floor cell's centre and
  // nothing else: not a wall, not the chasm, not the block's cell (AntFall's layout).
  const WorldSpec fall = LoadWorldByName("AntFall");
  Rng r(5), untouched(5);
  EXPECT_EQ(SampleTrainingStart(fall, r), Eigen::Vector2d::Zero());
  EXPECT_TRUE(r == untouched);

  WorldSpec w = fall;
  w.train_starts = StartSampling::kFreeCells;
  std::set<std::pair<int, int>> floor, seen;
  for (int i = 0; i < w.grid.rows; ++i) {
    for (int j = 0; j < w.grid.cols; ++j) {
      const CellKind k = w.grid.At(i, j);
      if (k == CellKind::kFree || k == CellKind::kStart || k == CellKind::kGoal) {
        floor.insert({i, j});
      }
    }
  }
  ASSERT_GT(floor.size(), 3u);
  Rng rng(7);
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector2d s = SampleTrainingStart(w, rng);
    const std::optional<CellIndex> cell = CellAt(w, s.x(), s.y());
    ASSERT_TRUE(cell.has_value());
    ASSERT_TRUE(floor.count({cell->row, cell->col})) << "row " << cell->row << " col " << cell->col;
    EXPECT_EQ(s, CellCenter(w, *cell));
    seen.insert({cell->row, cell->col});
  }
  EXPECT_EQ(seen, floor);
}

TEST(WorldGeometry, EvalGoalCyclesByIndex) {
  const WorldSpec w = LoadWorldByName("AntBigMaze");
  EXPECT_EQ(EvalGoal(w, 0), Eigen::Vector2d(32, 8));
  EXPECT_EQ(EvalGoal(w, 1), Eigen::Vector2d(66, 0));
  EXPECT_EQ(EvalGoal(w, 2), Eigen::Vector2d(32, 8));
  // One goal: no draw is consumed.
  const WorldSpec m = LoadWorldByName("AntMaze");
  Rng r(1), untouched(1);
  EXPECT_EQ(EvalGoal(m, r), Eigen::Vector2d(0, 16));
  EXPECT_TRUE(r == untouched);
}

TEST(WorldGeometry, BfsReturnsEmptyForUnreachableOrOutsideGoals) {
  const WorldSpec w = Load(kU);
  EXPECT_TRUE(BfsPath(w, {0, 8}).empty());   // a wall
  EXPECT_TRUE(BfsPath(w, {99, 0}).empty());  // outside
  EXPECT_EQ(BfsPath(w, {0, 0}).size(), 1u);  // the start itself
  EXPECT_EQ(PathLength({}), 0.0);
}

TEST(WorldGeometry, GridHelpersRefuseArmWorlds) {
  const WorldSpec arm = LoadWorldByName("Reacher3D");
  EXPECT_THROW(CellCenter(arm, {0, 0}), Error);
  EXPECT_THROW(StaticBoxes(arm), Error);
  EXPECT_THROW(BfsPath(arm, {0, 0}), Error);
}

}  // namespace
}  // namespace brhpo
