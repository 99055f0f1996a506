#include "render/map_legend.h"

#include <cmath>

#include "common/text.h"
#include "worlds/loader/world_geometry.h"

namespace brhpo::render {
namespace {

Eigen::Vector3f Lift(const Eigen::Vector2d& xy, double z) {
  return Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                         static_cast<float>(z));
}

}  // namespace

float ScaleBarLength(float width_m) {
  const float target = std::max(width_m, 1e-6f) / 5.0f;
  const float decade = std::pow(10.0f, std::floor(std::log10(target)));
  float best = decade;
  for (float m : {1.0f, 2.0f, 5.0f}) {
    if (m * decade <= target * 1.0001f) best = m * decade;
  }
  return best;
}

MapLegend MakeMapLegend(const WorldSpec& spec, const MapLegendOptions& options) {
  MapLegend legend;
  if (spec.kind != WorldKind::kMaze) {
    legend.origin = spec.robot.base_offset.cast<float>();
    legend.axis_length = 0.2f;
    return legend;
  }
  const MazeGrid& g = spec.grid;
  const double s = spec.cell_size;
  const double floor_z = spec.elevation;
  const double top_z = spec.elevation + spec.wall_height;
  legend.origin = Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(floor_z));
  legend.axis_length = static_cast<float>(0.6 * s);

  // Outlines: every side of a wall cell whose neighbour is not a wall, at the wall tops; every
  // side of a chasm cell whose neighbour is neither a wall nor a chasm, at the floor.
  auto kind_at = [&](int i, int j, CellKind outside) {
    return g.InBounds(i, j) ? g.At(i, j) : outside;
  };
  const int di[4] = {-1, 1, 0, 0};
  const int dj[4] = {0, 0, -1, 1};
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const CellKind here = g.At(i, j);
      if (here != CellKind::kWall && here != CellKind::kChasm) continue;
      const Eigen::Vector2d c = CellCenter(spec, CellIndex{i, j});
      for (int k = 0; k < 4; ++k) {
        const CellKind there = kind_at(i + di[k], j + dj[k], CellKind::kFree);
        const bool edge = here == CellKind::kWall
                              ? there != CellKind::kWall
                              : there != CellKind::kWall && there != CellKind::kChasm;
        if (!edge) continue;
        // The side facing neighbour k: rows grow along +y, columns along +x.
        const Eigen::Vector2d n(dj[k], di[k]);
        const Eigen::Vector2d t(-n.y(), n.x());
        const Eigen::Vector2d mid = c + 0.5 * s * n;
        const double z = here == CellKind::kWall ? top_z : floor_z;
        legend.outlines.push_back({Lift(mid - 0.5 * s * t, z), Lift(mid + 0.5 * s * t, z)});
      }
    }
  }

  // Goal numbers, in the order of eval_goals, when there is more than one goal.
  if (spec.eval_goals.points.size() > 1) {
    for (size_t k = 0; k < spec.eval_goals.points.size(); ++k) {
      const Eigen::VectorXd& p = spec.eval_goals.points[k];
      legend.goal_labels.push_back(
          {Eigen::Vector3f(static_cast<float>(p[0]), static_cast<float>(p[1]),
                           static_cast<float>(p.size() >= 3 ? p[2] : floor_z)),
           std::to_string(k + 1)});
    }
  }

  // Cell coordinates along the edges: anchored on the grid's top edge above each column and on
  // its left edge beside each row.
  if (options.grid_labels) {
    const Eigen::Vector2d first = CellCenter(spec, CellIndex{0, 0});
    for (int j = 0; j < g.cols; ++j) {
      const Eigen::Vector2d c = CellCenter(spec, CellIndex{0, j});
      legend.column_labels.push_back(
          {Lift(Eigen::Vector2d(c.x(), first.y() - 0.5 * s), top_z), FormatNumber(c.x())});
    }
    for (int i = 0; i < g.rows; ++i) {
      const Eigen::Vector2d c = CellCenter(spec, CellIndex{i, 0});
      legend.row_labels.push_back(
          {Lift(Eigen::Vector2d(first.x() - 0.5 * s, c.y()), top_z), FormatNumber(c.y())});
    }
  }
  return legend;
}

}  // namespace brhpo::render
