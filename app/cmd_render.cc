// `brhpo render`: argument parsing and wiring of the run directory's recorded trajectories
// (agent/brhpo/run_directory.h) or a checkpoint's evaluation with every visual's pose
// (agent/brhpo/checkpoint_eval.h on sim/tasks' MakeEnv) into the renderer's video and stills
// (render/episode_render.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "agent/brhpo/checkpoint_eval.h"
#include "agent/brhpo/run_directory.h"
#include "app/commands.h"
#include "common/error.h"
#include "render/episode_render.h"
#include "render/scene_renderer.h"
#include "render/video_writer.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::app {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string run, checkpoint;
  int episodes = 1;
  bool recorded = false;
  int64_t step = -1;
  render::EpisodeRenderOptions draw;
};

void RunRender(const RenderArgs& a) {
  const BrhpoConfig config = ReadRunConfig(a.run);
  render::EpisodeRenderOptions options = a.draw;
  if (options.video.empty()) options.video = (fs::path(a.run) / "render.mp4").string();
  render::CheckEpisodeRenderOptions(options);  // before an evaluation that may take minutes
  const WorldSpec spec = LoadWorldByNameOrPath(config.world);
  std::unique_ptr<TaskEnv> env;
  std::vector<Trajectory> trajectories;
  if (a.recorded) {
    trajectories = ReadRecordedTrajectories(a.run, a.step, a.episodes);
  } else {
    const std::string ckpt = ResolveCheckpoint(a.run, a.checkpoint);
    if (a.checkpoint == "best") std::printf("best evaluated checkpoint: %s\n", ckpt.c_str());
    if (!fs::exists(ckpt)) {
      throw Error(Location{ckpt, 0, 0, ""},
                  "no checkpoint (train the run first, or pass --recorded to draw the "
                  "trajectories it recorded)");
    }
    EnvOptions env_options = NoiseOptions(config.noise_sigma);
    env_options.record_poses = true;
    env = MakeEnv(spec, env_options);
    env->set_eval_episode(0);
    CheckpointEvalOptions eval;
    eval.episodes = eval.record = a.episodes;
    eval.visual_poses = &env->visual_poses();
    eval.visual_names = env->visual_names();
    eval.show_progress = true;
    trajectories = EvaluateCheckpoint(ckpt, config, *env, eval).trajectories;
  }
  auto simulator_scene = [&] {
    if (!env) env = MakeEnv(spec);
    return env->Snapshot();
  };
  render::RenderEpisodes(spec, std::move(trajectories), simulator_scene, options);
}

}  // namespace

void RegisterRenderCommands(CLI::App& app) {
  auto r = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Video of a run's evaluation episodes (from a checkpoint, or --recorded) plus a still PNG "
      "of each whole trajectory");
  cmd->add_option("run", r->run, "run directory")->required();
  cmd->add_option(
      "--checkpoint", r->checkpoint,
      "checkpoint file, or best (the best evaluation's; default: <run>/checkpoints/latest.ckpt)");
  cmd->add_option("--episodes", r->episodes, "episodes to run or draw")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--camera", r->draw.camera,
                  "top, follow or fixed (default: top for mazes, fixed for arm tasks)");
  cmd->add_option("--still-camera", r->draw.still_camera,
                  "camera of the stills (default: top for mazes, fixed for arm tasks)");
  cmd->add_option("-o,--out", r->draw.video,
                  "video file, .mp4 or .avi (default <run>/render.mp4); stills go next to it "
                  "as <stem>.png, <stem>-ep1.png, ...");
  cmd->add_flag("--recorded", r->recorded,
                "draw the trajectories recorded in <run>/trajectories/ (no physics)");
  cmd->add_option("--step", r->step,
                  "with --recorded: the training step of the recording (default: newest)");
  cmd->add_option("--size", r->draw.size, "frame size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--msaa", r->draw.msaa,
                  "multisample anti-aliasing samples per pixel, 1 = off, up to " +
                      std::to_string(render::kMaxMsaaSamples) +
                      " (default: 1 for the top camera, whose overlays are smoothed without it; "
                      "4 for follow and fixed; the stills 4)");
  cmd->add_option("--supersample", r->draw.supersample,
                  "render at N times the size and average down (stills at least 2)")
      ->check(CLI::Range(1, render::kMaxSupersample))
      ->capture_default_str();
  cmd->add_option("--fps", r->draw.fps, "frames per second of the video")
      ->check(CLI::PositiveNumber & CLI::Range(0.0, render::kMaxFps))
      ->capture_default_str();
  cmd->add_option("--stride", r->draw.stride, "draw every n-th step")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--first", r->draw.first, "draw only the first N steps of each episode (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--until-success", r->draw.until_success,
                "end each episode at its first successful step (as the released code does), "
                "so the red-to-blue shading spans the way to the goal");
  cmd->add_flag("--grid-labels", r->draw.grid_labels,
                "in pictures from above, write the x of each column and the y of each row along "
                "the grid's edges");
  cmd->callback([r] { RunRender(*r); });
}

}  // namespace brhpo::app
