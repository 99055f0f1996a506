#include "worlds/loader/world_geometry.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>

#include "common/error.h"

namespace brhpo {
namespace {

void RequireMaze(const WorldSpec& spec, const char* what) {
  if (spec.kind != WorldKind::kMaze) {
    throw Error(std::string(what) + ": world '" + spec.name + "' has no grid (an arm world)");
  }
}

int Index(const MazeGrid& grid, CellIndex c) { return c.row * grid.cols + c.col; }

// A cell drawn uniformly among those whose kind `keep` accepts: one rng.UniformInt over their
// count, the n-th in reading order; nullopt, with no draw, when there is none.
template <class Keep>
std::optional<CellIndex> DrawCell(const MazeGrid& grid, Rng& rng, Keep keep) {
  uint64_t count = 0;
  for (CellKind k : grid.kinds) count += keep(k) ? 1 : 0;
  if (count == 0) return std::nullopt;
  uint64_t pick = rng.UniformInt(count);
  for (int i = 0; i < grid.rows * grid.cols; ++i) {
    if (keep(grid.kinds[static_cast<size_t>(i)]) && pick-- == 0) {
      return CellIndex{i / grid.cols, i % grid.cols};
    }
  }
  return std::nullopt;
}

// Chasm cells a falling block can slide into: along each horizontal axis it moves on, in both
// directions, the first chasm cell within its travel (whole cells), stopping at walls.
bool IsBridgeable(const WorldSpec& spec, CellIndex cell) {
  const MazeGrid& grid = spec.grid;
  for (const BlockSpec& b : spec.blocks) {
    if (!b.moves_z) continue;
    for (int axis = 0; axis < 2; ++axis) {
      const bool moves = axis == 0 ? b.moves_x : b.moves_y;
      if (!moves) continue;
      for (int dir = -1; dir <= 1; dir += 2) {
        const double limit = dir < 0 ? -b.travel_low[axis] : b.travel_high[axis];
        for (int k = 1; k * spec.cell_size <= limit + 1e-9; ++k) {
          const CellIndex c = axis == 0 ? CellIndex{b.cell.row, b.cell.col + dir * k}
                                        : CellIndex{b.cell.row + dir * k, b.cell.col};
          if (!grid.InBounds(c.row, c.col)) break;
          const CellKind kind = grid.At(c.row, c.col);
          if (kind == CellKind::kWall) break;
          if (kind == CellKind::kChasm) {
            if (c == cell) return true;
            break;  // the block drops into the first chasm it meets
          }
        }
      }
    }
  }
  return false;
}

}  // namespace

Eigen::Vector2d CellCenter(const WorldSpec& spec, CellIndex cell) {
  RequireMaze(spec, "CellCenter");
  return {(cell.col - spec.grid.start.col) * spec.cell_size,
          (cell.row - spec.grid.start.row) * spec.cell_size};
}

std::optional<CellIndex> CellAt(const WorldSpec& spec, double x, double y) {
  RequireMaze(spec, "CellAt");
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  const double s = spec.cell_size;
  const double fc = std::floor(x / s + 0.5) + spec.grid.start.col;
  const double fr = std::floor(y / s + 0.5) + spec.grid.start.row;
  if (fc < 0 || fr < 0 || fc >= spec.grid.cols || fr >= spec.grid.rows) return std::nullopt;
  return CellIndex{static_cast<int>(fr), static_cast<int>(fc)};
}

const char* CellKindName(CellKind kind) {
  switch (kind) {
    case CellKind::kFree:
      return "free";
    case CellKind::kWall:
      return "wall";
    case CellKind::kStart:
      return "start";
    case CellKind::kGoal:
      return "goal";
    case CellKind::kBlock:
      return "block";
    case CellKind::kChasm:
      return "chasm";
  }
  return "?";
}

std::string DescribePlace(const WorldSpec& spec, double x, double y) {
  const std::optional<CellIndex> cell = CellAt(spec, x, y);
  if (!cell) return "outside the grid";
  const Eigen::Vector2d c = CellCenter(spec, *cell);
  char text[128];
  std::snprintf(text, sizeof text, "cell (%d, %d) at (%g, %g): %s", cell->row, cell->col, c.x(),
                c.y(), CellKindName(spec.grid.At(cell->row, cell->col)));
  return text;
}

std::vector<StaticBox> StaticBoxes(const WorldSpec& spec) {
  RequireMaze(spec, "StaticBoxes");
  const MazeGrid& grid = spec.grid;
  const double half = spec.cell_size / 2.0;
  std::vector<StaticBox> boxes;
  for (int i = 0; i < grid.rows; ++i) {
    for (int j = 0; j < grid.cols; ++j) {
      if (grid.At(i, j) != CellKind::kWall) continue;
      const Eigen::Vector2d c = CellCenter(spec, {i, j});
      boxes.push_back({StaticBox::Kind::kWall,
                       {i, j},
                       {c.x(), c.y(), spec.elevation + spec.wall_height / 2.0},
                       {half, half, spec.wall_height / 2.0}});
    }
  }
  if (spec.elevation > 0.0) {
    for (int i = 0; i < grid.rows; ++i) {
      for (int j = 0; j < grid.cols; ++j) {
        if (grid.At(i, j) == CellKind::kChasm) continue;
        const Eigen::Vector2d c = CellCenter(spec, {i, j});
        boxes.push_back({StaticBox::Kind::kPlatform,
                         {i, j},
                         {c.x(), c.y(), spec.elevation / 2.0},
                         {half, half, spec.elevation / 2.0}});
      }
    }
  }
  return boxes;
}

StaticBox BlockInitialBox(const BlockSpec& block) {
  return {StaticBox::Kind::kWall, block.cell, block.initial_center, block.half_size};
}

bool IsFree(const WorldSpec& spec, double x, double y) {
  const std::optional<CellIndex> cell = CellAt(spec, x, y);
  if (!cell) return false;
  const CellKind kind = spec.grid.At(cell->row, cell->col);
  return kind != CellKind::kWall && kind != CellKind::kChasm;
}

Eigen::VectorXd SampleTrainingGoal(const WorldSpec& spec, Rng& rng) {
  const GoalSamplingSpec& t = spec.train_goals;
  const int d = spec.goal_dim;
  Eigen::VectorXd g(d);
  switch (t.kind) {
    case GoalSampling::kFreeCells: {
      RequireMaze(spec, "SampleTrainingGoal");
      // A free cell, then a uniform point inside it.
      const std::optional<CellIndex> cell = DrawCell(
          spec.grid, rng, [](CellKind k) { return k != CellKind::kWall && k != CellKind::kChasm; });
      if (!cell) throw Error("SampleTrainingGoal: world '" + spec.name + "' has no free cell");
      const Eigen::Vector2d c = CellCenter(spec, *cell);
      const double h = spec.cell_size / 2.0;
      g[0] = rng.Uniform(c.x() - h, c.x() + h);
      g[1] = rng.Uniform(c.y() - h, c.y() + h);
      if (d == 3) g[2] = t.z;
      return g;
    }
    case GoalSampling::kBox: {
      // Rejection sampling; the loader checked that the box holds free space, and a cap on
      // the tries turns a pathological box into an error instead of a hang.
      for (int attempt = 0; attempt < 100000; ++attempt) {
        for (int a = 0; a < d; ++a) g[a] = rng.Uniform(t.box_low[a], t.box_high[a]);
        if (spec.kind != WorldKind::kMaze || IsFree(spec, g[0], g[1])) return g;
      }
      throw Error("SampleTrainingGoal: world '" + spec.name +
                  "': no free point found in the training box after 100000 draws");
    }
    case GoalSampling::kList:
      if (t.points.size() == 1) return t.points[0];
      return t.points[static_cast<size_t>(rng.UniformInt(t.points.size()))];
    case GoalSampling::kNormal:
      for (int a = 0; a < d; ++a) g[a] = rng.Normal(t.mean[a], t.sigma[a]);
      return g;
  }
  throw Error("SampleTrainingGoal: unknown sampling kind");
}

bool IsFloorCell(CellKind kind) {
  return kind == CellKind::kFree || kind == CellKind::kStart || kind == CellKind::kGoal;
}

Eigen::Vector2d SampleTrainingStart(const WorldSpec& spec, Rng& rng) {
  if (spec.train_starts == StartSampling::kStartCell) return Eigen::Vector2d::Zero();
  RequireMaze(spec, "SampleTrainingStart");
  const std::optional<CellIndex> cell = DrawCell(spec.grid, rng, IsFloorCell);
  if (!cell) throw Error("SampleTrainingStart: world '" + spec.name + "' has no floor cell");
  return CellCenter(spec, *cell);
}

Eigen::VectorXd EvalGoal(const WorldSpec& spec, int index) {
  const auto& p = spec.eval_goals.points;
  if (p.empty()) throw Error("EvalGoal: world '" + spec.name + "' has no evaluation goal");
  const int n = static_cast<int>(p.size());
  return p[static_cast<size_t>(((index % n) + n) % n)];
}

Eigen::VectorXd EvalGoal(const WorldSpec& spec, Rng& rng) {
  const auto& p = spec.eval_goals.points;
  if (p.empty()) throw Error("EvalGoal: world '" + spec.name + "' has no evaluation goal");
  if (p.size() == 1) return p[0];
  return p[static_cast<size_t>(rng.UniformInt(p.size()))];
}

bool IsPassable(const WorldSpec& spec, CellIndex cell) {
  RequireMaze(spec, "IsPassable");
  if (!spec.grid.InBounds(cell.row, cell.col)) return false;
  switch (spec.grid.At(cell.row, cell.col)) {
    case CellKind::kFree:
    case CellKind::kStart:
    case CellKind::kGoal:
    case CellKind::kBlock:
      return true;
    case CellKind::kWall:
      return false;
    case CellKind::kChasm:
      return IsBridgeable(spec, cell);
  }
  return false;
}

std::vector<Eigen::Vector2d> BfsPath(const WorldSpec& spec, const Eigen::Vector2d& goal) {
  RequireMaze(spec, "BfsPath");
  const MazeGrid& grid = spec.grid;
  const std::optional<CellIndex> target = CellAt(spec, goal.x(), goal.y());
  if (!target || !IsPassable(spec, *target)) return {};
  std::vector<int> parent(static_cast<size_t>(grid.rows * grid.cols), -2);  // -2 = unseen
  std::deque<CellIndex> queue{grid.start};
  parent[static_cast<size_t>(Index(grid, grid.start))] = -1;
  const int dr[4] = {-1, 1, 0, 0};
  const int dc[4] = {0, 0, -1, 1};
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    if (c == *target) break;
    for (int k = 0; k < 4; ++k) {
      const CellIndex n{c.row + dr[k], c.col + dc[k]};
      if (!IsPassable(spec, n) || parent[static_cast<size_t>(Index(grid, n))] != -2) continue;
      parent[static_cast<size_t>(Index(grid, n))] = Index(grid, c);
      queue.push_back(n);
    }
  }
  if (parent[static_cast<size_t>(Index(grid, *target))] == -2) return {};
  std::vector<Eigen::Vector2d> path;
  for (int at = Index(grid, *target); at >= 0; at = parent[static_cast<size_t>(at)]) {
    path.push_back(CellCenter(spec, {at / grid.cols, at % grid.cols}));
  }
  return {path.rbegin(), path.rend()};
}

double PathLength(const std::vector<Eigen::Vector2d>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

}  // namespace brhpo
