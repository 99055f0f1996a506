// Overlays drawn over a rendered scene, as plain data: the state trajectory as a polyline
// shading red -> blue over time, each subtask's subgoal as a triangle in the colour of its
// stretch of line (the paper's state-subgoal picture), and a caption burnt into the frame.
//
// Overlays are drawn after the scene, without depth test, so they are never hidden by walls.
// Their edges are anti-aliased analytically (a one-pixel ramp of coverage), so they look smooth
// without a multisample framebuffer.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "common/trajectory.h"
#include "render/map_legend.h"

namespace brhpo::render {

struct Overlay {
  std::vector<Eigen::Vector3f> path;         // world points of the polyline, m (n)
  std::vector<Eigen::Vector3f> path_colors;  // RGB in [0, 1] per point (n)
  struct Marker {
    Eigen::Vector3f position = Eigen::Vector3f::Zero();  // world, m
    Eigen::Vector3f color = Eigen::Vector3f::Zero();     // RGB in [0, 1]
  };
  std::vector<Marker> subgoals;      // drawn as upward triangles centred on the position
  bool draw_head = false;            // a dark dot at the path's last point (where the robot is)
  std::vector<std::string> caption;  // lines, top-left, white on a dark band
  float line_width = 3.0f;           // px at the output size
  float marker_size = 14.0f;         // px, side of a subgoal triangle at the output size
  // Axes, scale bar, outlines and labels of a top-down map (map_legend.h), drawn under the
  // path; null = none. Shared, so that a video's frames need not copy it.
  std::shared_ptr<const MapLegend> legend;
};

// The gradient of the paper's figure: t = 0 pure red (1, 0, 0), t = 1 pure blue (0, 0, 1),
// linear in RGB between; t is clamped to [0, 1].
Eigen::Vector3f TimeColor(float t);

// A goal-space point as a world point: 2-D goals (x, y) are lifted to z = plane_z; 3-D goals
// are used as they are. Other sizes throw brhpo::Error.
Eigen::Vector3f GoalToWorld(const Eigen::VectorXf& goal, float plane_z);

// The overlay of steps 0..upto of a trajectory (upto clamped to the last step; negative = all).
// Point t is coloured TimeColor(t / T) with T the trajectory's last step, so colours do not
// change while a video plays. Subtask i appears once it has started (start_step <= upto); its
// triangle sits at its absolute subgoal, coloured TimeColor at the middle of its stretch
// ((start_step + end_step) / 2). Throws brhpo::Error when the trajectory has no steps or a
// subgoal's size differs from goal_dim.
Overlay TrajectoryOverlay(const Trajectory& trajectory, int upto, float plane_z);

// "AntMaze  step 120/500  success yes  mean R 0.63": the task, the step shown, the episode's
// success and the mean reachability of the subtasks finished by that step ("-" when none).
std::string TrajectoryCaption(const Trajectory& trajectory, int upto);

}  // namespace brhpo::render
