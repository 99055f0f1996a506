// Pure geometry on a WorldSpec: cell centres, static boxes, free-space tests, goal draws and
// breadth-first paths. No Bullet, no allocation except where a vector is returned.
//
// Cell convention (docs/tasks.md, "Conventions"): cell (row i, col j) is centred at
// x = (j - j_start) * S, y = (i - i_start) * S; the cell covers [x - S/2, x + S/2) x
// [y - S/2, y + S/2). These functions need a maze world unless said otherwise; called on an
// arm world they throw brhpo::Error (a caller's bug, not user input).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/rng.h"
#include "worlds/loader/world_spec.h"

namespace brhpo {

// World (x, y) of a cell's centre, m.
Eigen::Vector2d CellCenter(const WorldSpec& spec, CellIndex cell);
// The cell containing (x, y); std::nullopt when the point lies outside the grid.
std::optional<CellIndex> CellAt(const WorldSpec& spec, double x, double y);

// A cell kind as a word: free, wall, start, goal, block (the cell a block starts in) or chasm.
const char* CellKindName(CellKind kind);
// Where a point lies, for reports: "cell (row, col) at (x, y): kind", the cell's centre in
// metres, e.g. "cell (4, 2) at (8, 24): free"; "outside the grid" for a point in no cell.
std::string DescribePlace(const WorldSpec& spec, double x, double y);

// An axis-aligned box in the world frame.
struct StaticBox {
  enum class Kind { kWall, kPlatform };
  Kind kind = Kind::kWall;
  CellIndex cell;                                       // the grid cell it fills
  Eigen::Vector3d center = Eigen::Vector3d::Zero();     // m
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // m
};

// Every fixed box of a maze: one wall box per wall cell, half-size (S/2, S/2, wall_height/2),
// centred at z = elevation + wall_height/2; and, when elevation > 0, one platform box per
// non-chasm cell, half-size (S/2, S/2, elevation/2) centred at z = elevation/2. The ground
// plane (z = 0) is not listed. Walls first, in reading order, then platforms.
std::vector<StaticBox> StaticBoxes(const WorldSpec& spec);

// A block's box at reset (center = block.initial_center, half_size = block.half_size).
StaticBox BlockInitialBox(const BlockSpec& block);

// True when (x, y) lies inside the grid in a cell with floor at the elevation that is not a
// wall: free, start, goal and block cells (blocks move). Chasm cells and points outside the
// grid are not free.
bool IsFree(const WorldSpec& spec, double x, double y);

// One training goal (goal_dim) drawn with rng as spec.train_goals says. Works for every world
// kind (kFreeCells and kBox need a maze). Never returns a point where IsFree is false for
// kFreeCells and kBox. Deterministic for a given rng state.
Eigen::VectorXd SampleTrainingGoal(const WorldSpec& spec, Rng& rng);

// Floor a robot can stand on at reset: free, start and goal cells (not walls, chasms or block
// cells).
bool IsFloorCell(CellKind kind);

// Where a training episode starts, as the (x, y) offset from the start cell's centre (the
// origin): zero, with no draw from rng, for StartSampling::kStartCell (every arm world);
// for kFreeCells the centre of a floor cell (free, start or goal: not a wall, chasm or block
// cell), uniformly.
Eigen::Vector2d SampleTrainingStart(const WorldSpec& spec, Rng& rng);

// Evaluation goal of episode `index` (points[index % size]); for kCycle worlds, and usable on
// any world to enumerate the list.
Eigen::VectorXd EvalGoal(const WorldSpec& spec, int index);
// Evaluation goal for one episode by the world's pick rule: kRandom draws one uniformly with
// rng; kCycle returns points[0] when there is one point, otherwise draws uniformly too (a
// caller that wants cycling uses the index overload). Always consumes exactly one draw when
// size > 1 and none when size == 1.
Eigen::VectorXd EvalGoal(const WorldSpec& spec, Rng& rng);

// Cells a breadth-first search may pass: free, start, goal and block cells (a block can be
// pushed away), and chasm cells that some block able to fall can slide into (it bridges them,
// as in AntFall). 4-connected.
bool IsPassable(const WorldSpec& spec, CellIndex cell);

// Shortest 4-connected path over passable cells from the start cell to `goal`'s cell, as the
// list of cell centres from the start (0, 0) to the goal cell's centre inclusive. Empty when
// the goal's cell is outside the grid or not reachable. Ties are broken in the fixed order
// up, down, left, right (-row, +row, -col, +col), so the path is deterministic.
std::vector<Eigen::Vector2d> BfsPath(const WorldSpec& spec, const Eigen::Vector2d& goal);

// Length of a polyline, m (sum of segment lengths; 0 for fewer than two points).
double PathLength(const std::vector<Eigen::Vector2d>& path);

}  // namespace brhpo
