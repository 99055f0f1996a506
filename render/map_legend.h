// What a top-down map shows besides the scene, as plain data in world coordinates: the x and y
// axes at the origin (the start), a scale bar in metres, the outlines of walls and chasms,
// numbers at the evaluation goals when there are several, and optionally the cell coordinates
// along the grid's edges (the x of each column, the y of each row, as `brhpo world show`
// prints them).
//
// Built from a WorldSpec by MakeMapLegend; drawn by SceneRenderer when an Overlay carries it
// (Overlay::legend): outlines, axes and the scale bar after the scene and before the
// trajectory, text last. The scale bar and the grid labels need an orthographic camera (the
// `top` camera) and are left out of perspective pictures; the rest is projected like any
// world point, so it stays on the walls it outlines in every camera.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "worlds/loader/world_spec.h"

namespace brhpo::render {

struct MapLegend {
  struct Label {
    Eigen::Vector3f position = Eigen::Vector3f::Zero();  // world, m: where the text is anchored
    std::string text;
  };
  struct Segment {
    Eigen::Vector3f a = Eigen::Vector3f::Zero();  // world, m
    Eigen::Vector3f b = Eigen::Vector3f::Zero();
  };
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // where the x and y arrows start, m
  float axis_length = 1.0f;                          // m, the length of each arrow
  // Edges between a wall cell and a cell that is not a wall (or the outside of the grid), at
  // the wall tops; and the rims of chasm cells at the floor's height.
  std::vector<Segment> outlines;
  // "1", "2", ... at the evaluation goals (two or more); drawn up and right of the point.
  std::vector<Label> goal_labels;
  // x of each column's centre, anchored on the grid's top edge, drawn just above it; y of each
  // row's centre, anchored on the left edge, drawn just left of it (right-aligned). The top
  // camera's default margin is too narrow for them: ask MakeCamera for kGridLabelMargin.
  std::vector<Label> column_labels;
  std::vector<Label> row_labels;
  bool scale_bar = true;  // a bar of a round length in metres, bottom right
};

// The top camera's margin (a fraction of the larger side) that leaves room for grid labels.
inline constexpr float kGridLabelMargin = 0.09f;

struct MapLegendOptions {
  bool grid_labels = false;  // fill column_labels and row_labels (`--grid-labels`)
};

// The legend of a maze world: axes at the start cell's centre on its floor, each arrow 0.6 of
// a cell long; outlines of the walls and chasms; goal numbers in the order of eval_goals;
// grid labels when asked. Arm worlds get the axes at the robot's base (0.2 m arrows) and the
// scale bar only. Never throws for a WorldSpec the loader accepted.
MapLegend MakeMapLegend(const WorldSpec& spec, const MapLegendOptions& options = {});

// The bar's length for a picture `width_m` metres wide: the largest 1, 2 or 5 times a power of
// ten that is at most a fifth of the width (e.g. 88 m -> 10 m, 21.6 m -> 2 m). width_m > 0.
float ScaleBarLength(float width_m);

}  // namespace brhpo::render
