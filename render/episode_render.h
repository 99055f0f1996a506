// What `brhpo render` makes of a run's episodes, given as trajectories (recorded by the trainer,
// or fresh from a checkpoint with every visual's pose): a video of them one after another, and
// beside it a still of each whole episode (<stem>.png, <stem>-ep1.png, ...), both seen from above
// unless asked otherwise (top for mazes, fixed for arm worlds). Pictures from above are maps:
// the training-goal region, chasm pits and the legend (world_scene.h, map_legend.h). The video's
// frames are counted on stderr (common/progress.h); each file written is reported in one line.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "common/trajectory.h"
#include "sim/scene.h"
#include "worlds/loader/world_spec.h"

namespace brhpo::render {

struct EpisodeRenderOptions {
  std::string video;             // .mp4 or .avi (video_writer.h); the stills go beside it
  std::string camera;            // of the video: top, follow or fixed; "" = from above
  std::string still_camera;      // of the stills; "" = from above
  std::string size = "640x480";  // WIDTHxHEIGHT (ParseImageSize), both even (a video's frames)
  int msaa = -1;        // samples per pixel, 1..kMaxMsaaSamples; -1 = DefaultMsaa of the video's
                        // camera, and 4 for the stills
  int supersample = 1;  // 1..kMaxSupersample; the stills at least 2
  double fps = 25.0;
  int stride = 1;              // draw every n-th step (>= 1)
  int first = 0;               // draw only steps 0..first of each episode (0 = all)
  bool until_success = false;  // end each episode at its first step within the success radius
  bool grid_labels = false;    // in pictures from above, the x of each column, the y of each row
};

// Checks, before any episode is made (an evaluation may take minutes), what RenderEpisodes
// would refuse: camera names, msaa, supersample, stride, first and size. Throws brhpo::Error
// naming the flag (--camera, --still-camera, --msaa, --supersample, --stride, --first, --size).
void CheckEpisodeRenderOptions(const EpisodeRenderOptions& options);

// Truncates the trajectories as asked (--until-success with spec's success radius, then
// --first), draws them and writes the files. simulator_scene gives the simulator's visuals
// (GoalEnv::Snapshot() of the world's environment) and is called only when every trajectory
// carries poses; otherwise (or when it is null) the world alone is drawn (WorldPreviewScene),
// with a dot where the robot is. Reports "<video> (N frames, WxH, codec)" and
// "<still> (episode E: success yes|no, final distance D)" lines on `report`. Throws
// brhpo::Error: CheckEpisodeRenderOptions's, the renderer's, the video's and the PNGs'.
void RenderEpisodes(const WorldSpec& spec, std::vector<Trajectory> trajectories,
                    const std::function<Scene()>& simulator_scene,
                    const EpisodeRenderOptions& options, std::FILE* report = stdout);

}  // namespace brhpo::render
