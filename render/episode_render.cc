#include "render/episode_render.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <memory>

#include "common/error.h"
#include "common/progress.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/map_legend.h"
#include "render/scene_renderer.h"
#include "render/trajectory_video.h"
#include "render/video_writer.h"
#include "render/world_scene.h"

namespace brhpo::render {
namespace {

namespace fs = std::filesystem;

// The camera a world is best seen with from above: top-down for mazes, fixed for arms.
CameraKind OverviewCamera(const WorldSpec& spec) {
  return spec.kind == WorldKind::kMaze ? CameraKind::kTop : CameraKind::kFixed;
}

CameraKind CameraOf(const std::string& name, const std::string& field, const WorldSpec& spec) {
  return name.empty() ? OverviewCamera(spec) : ParseCameraKind(name, field);
}

}  // namespace

void CheckEpisodeRenderOptions(const EpisodeRenderOptions& o) {
  if (o.stride < 1) throw Error(Location{"", 0, 0, "--stride"}, "must be >= 1");
  if (o.first < 0) throw Error(Location{"", 0, 0, "--first"}, "must be >= 0");
  if (!o.camera.empty()) ParseCameraKind(o.camera);
  if (!o.still_camera.empty()) ParseCameraKind(o.still_camera, "--still-camera");
  if (o.msaa != -1 && (o.msaa < 1 || o.msaa > kMaxMsaaSamples)) {
    throw Error(Location{"", 0, 0, "--msaa"}, "must be in 1.." + std::to_string(kMaxMsaaSamples));
  }
  if (o.supersample < 1 || o.supersample > kMaxSupersample) {
    throw Error(Location{"", 0, 0, "--supersample"},
                "must be in 1.." + std::to_string(kMaxSupersample));
  }
  int width = 0, height = 0;
  ParseImageSize(o.size, "--size", &width, &height);
  if (width % 2 != 0 || height % 2 != 0) {
    throw Error(Location{"", 0, 0, "--size"}, "video sizes must be even, got '" + o.size + "'");
  }
}

void RenderEpisodes(const WorldSpec& spec, std::vector<Trajectory> trajectories,
                    const std::function<Scene()>& simulator_scene, const EpisodeRenderOptions& a,
                    std::FILE* report) {
  CheckEpisodeRenderOptions(a);
  RenderOptions options;
  ParseImageSize(a.size, "--size", &options.width, &options.height);
  options.supersample = a.supersample;
  const std::string still = (fs::path(a.video).parent_path() / fs::path(a.video).stem()).string();

  for (Trajectory& t : trajectories) {
    if (a.until_success) TruncateTrajectory(FirstSuccessStep(t, spec.success_radius), &t);
    TruncateTrajectory(a.first, &t);
  }

  // The scene: the simulator's visuals when the trajectories carry poses, else the world alone.
  bool with_poses = true;
  for (const Trajectory& t : trajectories) with_poses = with_poses && !t.poses.empty();
  const Scene base = with_poses && simulator_scene ? simulator_scene() : WorldPreviewScene(spec);

  // Pictures from above are maps: the training-goal region, chasm pits and the legend.
  Scene map_base = base;
  AddMapVisuals(spec, &map_base);
  MapLegendOptions legend_options;
  legend_options.grid_labels = a.grid_labels;
  ReplayOptions replay;
  replay.camera = CameraOf(a.camera, "--camera", spec);
  replay.frame_stride = a.stride;
  replay.legend = std::make_shared<const MapLegend>(MakeMapLegend(spec, legend_options));
  if (a.grid_labels) replay.top_margin = kGridLabelMargin;
  auto scene_for = [&](CameraKind camera) -> const Scene& {
    return camera == CameraKind::kTop ? map_base : base;
  };
  auto options_for = [&](CameraKind camera, RenderOptions o) {
    if (camera == CameraKind::kTop) ApplyMapStyle(spec, &o);
    return o;
  };
  RenderOptions video_options = options_for(replay.camera, options);
  video_options.msaa_samples = a.msaa > 0 ? a.msaa : DefaultMsaa(replay.camera);
  SceneRenderer renderer(video_options);
  {
    VideoWriter video(a.video, options.width, options.height, a.fps);
    ProgressCounter progress("render", "frame");
    const int frames = WriteTrajectoryVideo(renderer, scene_for(replay.camera), trajectories,
                                            replay, &video, std::ref(progress));
    video.Close();
    std::fprintf(report, "%s (%d frames, %dx%d, %s)\n", a.video.c_str(), frames, options.width,
                 options.height, video.codec().c_str());
    std::fflush(report);
  }
  // Stills of whole episodes, from above by default (the paper's state-subgoal picture).
  ReplayOptions overview = replay;
  overview.camera = CameraOf(a.still_camera, "--still-camera", spec);
  RenderOptions still_options = options_for(overview.camera, options);
  still_options.supersample = std::max(a.supersample, 2);
  still_options.msaa_samples = a.msaa > 0 ? a.msaa : 4;  // one picture: the finest
  SceneRenderer still_renderer(still_options);
  for (size_t e = 0; e < trajectories.size(); ++e) {
    const std::string path = still + (e == 0 ? "" : "-ep" + std::to_string(e)) + ".png";
    WritePng(RenderTrajectoryFrame(still_renderer, scene_for(overview.camera), trajectories[e], -1,
                                   overview),
             path);
    const Trajectory& t = trajectories[e];
    std::fprintf(report, "%s (episode %d: success %s, final distance %.2f)\n", path.c_str(),
                 t.episode, t.success ? "yes" : "no", t.final_distance);
  }
}

}  // namespace brhpo::render
