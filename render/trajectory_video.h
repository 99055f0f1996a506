// Replaying recorded trajectories as pictures and videos, without physics.
//
// A base Scene gives every visual's shape (from GoalEnv::Snapshot or WorldPreviewScene); a
// Trajectory gives, per step, the achieved goal and optionally each named visual's pose. Frame
// t shows the visuals at step t, the path of steps 0..t, the subgoals proposed so far and a
// caption (task, step, success, mean R).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/trajectory.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/map_legend.h"
#include "render/scene_renderer.h"
#include "render/video_writer.h"
#include "sim/scene.h"

namespace brhpo::render {

// Moves the visuals named in `names` to `poses` (7 numbers each: px py pz qw qx qy qz).
// Throws brhpo::Error when the sizes disagree or a name is not in the scene.
void ApplyPoses(const std::vector<std::string>& names, const std::vector<float>& poses,
                Scene* scene);

struct ReplayOptions {
  CameraKind camera = CameraKind::kTop;
  int frame_stride = 1;  // render every n-th step (the last step is always rendered)
  // z at which 2-D paths and subgoals are drawn, m above Scene::floor_height.
  float path_height = 0.05f;
  // Draw a dot at the current point when the trajectory carries no poses (nothing else shows
  // where the robot is).
  bool head_without_poses = true;
  // The map legend (axes, scale bar, outlines, goal numbers) of frames seen by the top camera;
  // null = none. Other cameras never draw it.
  std::shared_ptr<const MapLegend> legend;
  float top_margin = 0.04f;  // the top camera's margin (TopDownCamera)
};

// One frame: the scene at step t with the overlay of steps 0..t (t < 0 or past the end = the
// last step, i.e. the whole trajectory: the still picture).
Image RenderTrajectoryFrame(SceneRenderer& renderer, const Scene& base,
                            const Trajectory& trajectory, int t, const ReplayOptions& options);
// The same into *out, reusing its pixels (a video's frames).
void RenderTrajectoryFrame(SceneRenderer& renderer, const Scene& base, const Trajectory& trajectory,
                           int t, const ReplayOptions& options, Image* out);

// Called after each frame with (frames done, frames in all).
using ProgressFn = std::function<void(int, int)>;

// The number of frames WriteTrajectoryVideo writes for these trajectories.
int ReplayFrameCount(const std::vector<Trajectory>& trajectories, const ReplayOptions& options);

// Appends the frames of every trajectory, one after another, to `video` (whose size must be
// the renderer's). Returns the number of frames written.
int WriteTrajectoryVideo(SceneRenderer& renderer, const Scene& base,
                         const std::vector<Trajectory>& trajectories, const ReplayOptions& options,
                         VideoWriter* video, const ProgressFn& progress = nullptr);

}  // namespace brhpo::render
