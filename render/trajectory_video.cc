#include "render/trajectory_video.h"

#include <algorithm>
#include <unordered_map>

#include "common/error.h"
#include "render/overlay.h"

namespace brhpo::render {
namespace {

int LastStep(const Trajectory& trajectory) {
  return static_cast<int>(trajectory.achieved.size()) - 1;
}

// Steps rendered for one trajectory: 0, stride, 2 * stride, ..., and always the last.
int FramesOf(const Trajectory& trajectory, int stride) {
  const int last = LastStep(trajectory);
  if (last < 0) return 0;
  return last / stride + 1 + (last % stride != 0 ? 1 : 0);
}

}  // namespace

void ApplyPoses(const std::vector<std::string>& names, const std::vector<float>& poses,
                Scene* scene) {
  if (poses.size() != 7 * names.size()) {
    throw Error("render: " + std::to_string(poses.size()) + " pose numbers for " +
                std::to_string(names.size()) + " visuals (expected 7 each)");
  }
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < scene->visuals.size(); ++i) index.emplace(scene->visuals[i].name, i);
  for (size_t k = 0; k < names.size(); ++k) {
    const auto it = index.find(names[k]);
    if (it == index.end()) {
      throw Error("render: the trajectory moves visual '" + names[k] +
                  "', which the scene does not have (was it recorded in another world?)");
    }
    const float* p = poses.data() + 7 * k;
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.linear() = Eigen::Quaternionf(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3f(p[0], p[1], p[2]);
    scene->visuals[it->second].pose = pose;
  }
}

Image RenderTrajectoryFrame(SceneRenderer& renderer, const Scene& base,
                            const Trajectory& trajectory, int t, const ReplayOptions& options) {
  Image image;
  RenderTrajectoryFrame(renderer, base, trajectory, t, options, &image);
  return image;
}

void RenderTrajectoryFrame(SceneRenderer& renderer, const Scene& base, const Trajectory& trajectory,
                           int t, const ReplayOptions& options, Image* out) {
  const int last = LastStep(trajectory);
  if (last < 0) throw Error("render: trajectory of '" + trajectory.task + "' has no steps");
  if (t < 0 || t > last) t = last;

  Scene scene = base;
  const bool has_poses = !trajectory.poses.empty();
  if (has_poses) {
    const size_t i = std::min(static_cast<size_t>(t), trajectory.poses.size() - 1);
    ApplyPoses(trajectory.visual_names, trajectory.poses[i], &scene);
  }
  const float plane_z = base.floor_height + options.path_height;
  const Eigen::Vector3f here = GoalToWorld(trajectory.achieved[static_cast<size_t>(t)], plane_z);
  if (!has_poses || trajectory.goal_dim == 3) scene.focus = here;
  if (trajectory.desired_goal.size() == trajectory.goal_dim && trajectory.goal_dim > 0) {
    scene.has_goal = true;
    scene.goal = GoalToWorld(trajectory.desired_goal, base.floor_height + options.path_height);
  }
  if (has_poses && trajectory.goal_dim == 2) {
    // Follow the robot itself: the focus is the achieved point at the robot's height.
    scene.focus = Eigen::Vector3f(here.x(), here.y(), base.focus.z());
  }

  Overlay overlay = TrajectoryOverlay(trajectory, t, plane_z);
  overlay.draw_head = !has_poses && options.head_without_poses;
  if (options.camera == CameraKind::kTop) overlay.legend = options.legend;
  const RenderOptions& ro = renderer.options();
  const Camera camera = MakeCamera(options.camera, scene, ro.width, ro.height, options.top_margin);
  renderer.Render(scene, camera, &overlay, out);
}

int ReplayFrameCount(const std::vector<Trajectory>& trajectories, const ReplayOptions& options) {
  const int stride = std::max(options.frame_stride, 1);
  int frames = 0;
  for (const Trajectory& trajectory : trajectories) frames += FramesOf(trajectory, stride);
  return frames;
}

int WriteTrajectoryVideo(SceneRenderer& renderer, const Scene& base,
                         const std::vector<Trajectory>& trajectories, const ReplayOptions& options,
                         VideoWriter* video, const ProgressFn& progress) {
  const int stride = std::max(options.frame_stride, 1);
  const int total = ReplayFrameCount(trajectories, options);
  int done = 0;
  Image frame;
  for (const Trajectory& trajectory : trajectories) {
    const int last = LastStep(trajectory);
    for (int t = 0; t <= last; t += stride) {
      RenderTrajectoryFrame(renderer, base, trajectory, t, options, &frame);
      video->Write(frame);
      if (progress) progress(++done, total);
    }
    if (last % stride != 0) {
      RenderTrajectoryFrame(renderer, base, trajectory, last, options, &frame);
      video->Write(frame);
      if (progress) progress(++done, total);
    }
  }
  return done;
}

}  // namespace brhpo::render
