// `brhpo render`, `brhpo plot` and `brhpo world preview`: argument parsing and wiring
// of run directories, MakeEnv, the agent's evaluation and the renderer (render/).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo.h"
#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/evaluate.h"
#include "agent/brhpo/run_directory.h"
#include "agent/brhpo/trainer.h"
#include "agent/sac/checkpoint.h"
#include "app/commands.h"
#include "common/error.h"
#include "common/trajectory.h"
#include "experiments/report.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/map_legend.h"
#include "render/plot.h"
#include "render/scene_renderer.h"
#include "render/trajectory_video.h"
#include "render/video_writer.h"
#include "render/world_scene.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::app {
namespace {

namespace fs = std::filesystem;
using render::CameraKind;

// "640x480" -> (640, 480); throws brhpo::Error naming the option otherwise.
void ParseSize(const std::string& text, const std::string& option, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 16 || h < 16 || w > 8192 || h > 8192) {
    throw Error(Location{"", 0, 0, option}, "expected WIDTHxHEIGHT (16..8192), got '" + text + "'");
  }
  *width = w;
  *height = h;
}

// Reports progress of a long render on stderr: a rewritten line on a terminal, otherwise a
// line every 10 %.
class Progress {
  static double Now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

 public:
  Progress(std::string label, std::string unit)
      : label_(std::move(label)),
        unit_(std::move(unit)),
        tty_(isatty(STDERR_FILENO) != 0),
        start_(Now()) {}
  void operator()(int done, int total) {
    const double now = Now();
    const int decile = total > 0 ? 10 * done / total : 10;
    const bool last = done == total;
    if (tty_ ? (now - shown_ < 0.25 && !last) : (decile == decile_ && !last)) return;
    shown_ = now;
    decile_ = decile;
    const double rate = done / std::max(now - start_, 1e-9);
    open_ = tty_ && !last;
    std::fprintf(stderr, "%s%s: %s %d/%d (%.0f %ss/s)%s", tty_ ? "\r" : "", label_.c_str(),
                 unit_.c_str(), done, total, rate, unit_.c_str(), open_ ? "" : "\n");
    std::fflush(stderr);
  }
  // Ends a rewritten terminal line that stopped short of `total` (an episode ended early).
  void Finish() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
  }

 private:
  std::string label_;
  std::string unit_;
  bool tty_;
  bool open_ = false;
  double start_;
  double shown_ = -1e9;
  int decile_ = -1;
};

// The camera a world is best seen with from above: top-down for mazes, fixed for arms.
CameraKind OverviewCamera(const WorldSpec& spec) {
  return spec.kind == WorldKind::kMaze ? CameraKind::kTop : CameraKind::kFixed;
}

// The resolved config of a run directory (its config.txt), without opening its logs.
BrhpoConfig ReadRunConfig(const std::string& run) {
  if (!fs::is_directory(run)) throw Error(Location{run, 0, 0, ""}, "no such run directory");
  const std::string path = (fs::path(run) / "config.txt").string();
  if (!fs::exists(path))
    throw Error(Location{run, 0, 0, ""}, "not a run directory (no config.txt)");
  BrhpoConfig config;
  ApplyConfigFile(&config, path);
  return config;
}

std::string WorldLabel(const std::string& world) { return fs::path(world).stem().string(); }

// ---- world preview -------------------------------------------------------------------------

struct PreviewArgs {
  std::string world;
  std::string out;
  std::string size;
  std::string camera;
  bool grid_labels = false;
};

void RunPreview(const PreviewArgs& a) {
  const WorldSpec spec = LoadWorldByNameOrPath(a.world);
  render::PreviewOptions options;
  if (!a.camera.empty()) options.camera = render::ParseCameraKind(a.camera);
  if (!a.size.empty()) ParseSize(a.size, "--size", &options.width, &options.height);
  options.grid_labels = a.grid_labels;
  const render::Image image = render::RenderWorldPreview(spec, options);
  const std::string out = a.out.empty() ? spec.name + "-preview.png" : a.out;
  render::WritePng(image, out);
  std::printf("%s (%dx%d)\n", out.c_str(), image.width, image.height);
}

// ---- plot ----------------------------------------------------------------------------------

struct PlotArgs {
  std::vector<std::string> runs;
  std::string out = "curves.png";
  std::string title;
  std::string size;
  std::string right = "reachability";
};

// Runs that differ only in seed-like keys (experiments/report.h: seed, threads, steps, ...) are
// seeds of one config, for `brhpo plot` as for `brhpo report`.
using experiments::SeedLikeKey;

void RunPlot(const PlotArgs& a) {
  // Group the runs by their whole config.txt except the seed (and keys like it), in the order
  // first seen. A file, or a folder without config.txt, is a group of its own.
  struct Group {
    std::string key;
    bool has_config = false;
    BrhpoConfig config;
    render::CurveGroup curves;
  };
  std::vector<Group> groups;
  for (const std::string& run : a.runs) {
    std::string csv = run;
    Group g;
    if (fs::is_directory(run)) {
      csv = (fs::path(run) / "eval.csv").string();
      if (!fs::exists(csv)) {
        throw Error(Location{run, 0, 0, ""}, "no eval.csv (is this a run directory?)");
      }
      if (fs::exists(fs::path(run) / "config.txt")) {
        g.has_config = true;
        g.config = ReadRunConfig(run);
        for (const std::string& k : ConfigKeys()) {
          if (!SeedLikeKey(k)) g.key += k + "=" + GetConfigValue(g.config, k) + "\n";
        }
        g.curves.label = WorldLabel(g.config.world) + " " + AlgoName(g.config.algo);
      }
    } else if (!fs::exists(run)) {
      throw Error(Location{run, 0, 0, ""}, "no such run directory or eval.csv file");
    }
    if (!g.has_config) {
      g.key = "file:" + fs::path(run).lexically_normal().string();
      g.curves.label = fs::path(run).lexically_normal().string();
    }
    auto it =
        std::find_if(groups.begin(), groups.end(), [&](const Group& x) { return x.key == g.key; });
    if (it == groups.end()) {
      groups.push_back(std::move(g));
      it = groups.end() - 1;
    }
    it->curves.runs.push_back(render::ReadEvalCsv(csv));
  }
  // Groups of one world and algorithm that differ in other keys: name those keys in the label.
  std::vector<std::string> labels;
  for (const Group& g : groups) labels.push_back(g.curves.label);
  for (size_t i = 0; i < groups.size(); ++i) {
    if (!groups[i].has_config) continue;
    std::string extra;
    for (const std::string& k : ConfigKeys()) {
      if (SeedLikeKey(k) || k == "world" || k == "algo") continue;
      const std::string value = GetConfigValue(groups[i].config, k);
      bool differs = false;
      for (size_t j = 0; j < groups.size(); ++j) {
        differs = differs || (j != i && groups[j].has_config && labels[j] == labels[i] &&
                              GetConfigValue(groups[j].config, k) != value);
      }
      if (differs) extra += " " + k + "=" + value;
    }
    groups[i].curves.label += extra;
  }
  std::vector<render::CurveGroup> curves;
  for (Group& g : groups) {
    if (g.curves.runs.size() > 1) {
      g.curves.label += " (" + std::to_string(g.curves.runs.size()) + " seeds)";
    }
    curves.push_back(std::move(g.curves));
  }
  render::PlotOptions options;
  options.title = a.title;
  if (!a.size.empty()) ParseSize(a.size, "--size", &options.width, &options.height);
  if (a.right == "final_distance") options.right = render::Metric::kFinalDistance;
  const render::Image image = render::PlotCurves(curves, options);
  render::WritePng(image, a.out);
  std::printf("%s (%zu runs in %zu groups)\n", a.out.c_str(), a.runs.size(), curves.size());
  for (const render::CurveGroup& g : curves) {
    std::printf("  %s: %zu run%s\n", g.label.c_str(), g.runs.size(), g.runs.size() == 1 ? "" : "s");
  }
}

// ---- render --------------------------------------------------------------------------------

struct RenderArgs {
  std::string run;
  std::string checkpoint;
  int episodes = 1;
  std::string camera;
  std::string still_camera;
  std::string out;
  bool recorded = false;
  int64_t step = -1;
  std::string size = "640x480";
  int msaa = -1;  // -1: render::DefaultMsaa of the camera (1 for top, 4 for the others)
  int supersample = 1;
  double fps = 25.0;
  int stride = 1;
  int first = 0;  // 0 = whole episodes
  bool until_success = false;
  bool grid_labels = false;
};

// Keeps steps 0..last of a trajectory (subtasks that started by then, their ends clamped).
void Truncate(int last, Trajectory* t) {
  if (last <= 0 || static_cast<int>(t->achieved.size()) <= last + 1) return;
  t->achieved.resize(static_cast<size_t>(last) + 1);
  if (t->poses.size() > t->achieved.size()) t->poses.resize(t->achieved.size());
  std::vector<SubtaskRecord> kept;
  for (SubtaskRecord s : t->subtasks) {
    if (s.start_step > last) continue;
    s.end_step = std::min(s.end_step, last);
    kept.push_back(s);
  }
  t->subtasks = std::move(kept);
}

// The first step at which the achieved goal is within `radius` of the desired goal (the task's
// success test), or -1 when no step is.
int FirstSuccessStep(const Trajectory& t, double radius) {
  if (t.desired_goal.size() != t.goal_dim) return -1;
  for (size_t i = 0; i < t.achieved.size(); ++i) {
    if (t.achieved[i].size() == t.goal_dim && (t.achieved[i] - t.desired_goal).norm() <= radius) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

// Trajectories recorded in <run>/trajectories/ at one training step (the newest by default),
// ordered by episode.
std::vector<Trajectory> RecordedTrajectories(const std::string& run, int64_t step, int episodes) {
  const fs::path dir = fs::path(run) / "trajectories";
  if (!fs::is_directory(dir)) {
    throw Error(Location{dir.string(), 0, 0, ""},
                "no recorded trajectories (train records them at each evaluation)");
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<Trajectory> all;
  for (const std::string& f : files) all.push_back(ReadTrajectory(f));
  if (all.empty()) throw Error(Location{dir.string(), 0, 0, ""}, "no *.json trajectories");
  int64_t chosen = step;
  if (chosen < 0) {
    for (const Trajectory& t : all) chosen = std::max(chosen, t.train_step);
  }
  std::vector<Trajectory> picked;
  for (Trajectory& t : all) {
    if (t.train_step == chosen) picked.push_back(std::move(t));
  }
  if (picked.empty()) {
    throw Error(Location{dir.string(), 0, 0, "--step"},
                "no trajectory recorded at step " + std::to_string(step));
  }
  std::sort(picked.begin(), picked.end(),
            [](const Trajectory& x, const Trajectory& y) { return x.episode < y.episode; });
  if (episodes > 0 && static_cast<int>(picked.size()) > episodes) picked.resize(episodes);
  return picked;
}

// A GoalEnv that forwards to a TaskEnv built with record_poses and keeps every visual's pose
// after each Reset and Step, one list per episode: the frames of a video of the evaluation.
class PoseRecorder final : public GoalEnv {
 public:
  PoseRecorder(TaskEnv* env, Progress* progress, int total_steps)
      : env_(env), progress_(progress), total_(total_steps) {}

  std::string name() const override { return env_->name(); }
  int observation_dim() const override { return env_->observation_dim(); }
  int action_dim() const override { return env_->action_dim(); }
  int goal_dim() const override { return env_->goal_dim(); }
  const BoxSpace& action_space() const override { return env_->action_space(); }
  const BoxSpace& subgoal_space() const override { return env_->subgoal_space(); }
  int max_episode_steps() const override { return env_->max_episode_steps(); }
  float success_radius() const override { return env_->success_radius(); }
  double control_period() const override { return env_->control_period(); }
  float TaskReward(const Eigen::Ref<const Eigen::VectorXf>& achieved,
                   const Eigen::Ref<const Eigen::VectorXf>& desired) const override {
    return env_->TaskReward(achieved, desired);
  }
  BoxSpace goal_bounds() const override { return env_->goal_bounds(); }
  bool IsFreeGoal(const Eigen::Ref<const Eigen::VectorXf>& goal) const override {
    return env_->IsFreeGoal(goal);
  }
  Scene Snapshot() const override { return env_->Snapshot(); }

  void Reset(Rng& rng, GoalMode mode, ResetResult* out) override {
    env_->Reset(rng, mode, out);
    poses_.emplace_back();
    Keep();
  }
  void Step(const Eigen::Ref<const Eigen::VectorXf>& action, StepResult* out) override {
    env_->Step(action, out);
    Keep();
    (*progress_)(std::min(++steps_, total_), total_);
  }

  // Poses of episode e: one per recorded point (the state after Reset, then after each Step).
  std::vector<std::vector<float>>& episode(size_t e) { return poses_.at(e); }

 private:
  void Keep() {
    const Eigen::VectorXf& p = env_->visual_poses();
    poses_.back().emplace_back(p.data(), p.data() + p.size());
  }

  TaskEnv* env_;
  Progress* progress_;
  int total_;
  int steps_ = 0;
  std::vector<std::vector<std::vector<float>>> poses_;
};

// Runs evaluation episodes of the run's checkpoint (the trainer's evaluation protocol, seed and
// goals), recording every visual's pose per step.
std::vector<Trajectory> EvaluateCheckpoint(const BrhpoConfig& config, const std::string& path,
                                           int episodes, TaskEnv* env) {
  const TrainedPolicy policy = LoadTrainedPolicy(Checkpoint::Load(path), config, EnvSpec::Of(*env));
  env->set_eval_episode(0);
  Rng rng = EvalRng(config.seed);
  Progress progress("evaluate", "step");
  PoseRecorder recorder(env, &progress, episodes * env->max_episode_steps());
  const EvalResult result =
      Evaluate(recorder, *policy.agent, episodes, episodes, rng, policy.env_steps);
  progress.Finish();
  std::vector<Trajectory> trajectories = result.trajectories;
  for (size_t e = 0; e < trajectories.size(); ++e) {
    Trajectory& t = trajectories[e];
    std::vector<std::vector<float>>& p = recorder.episode(e);
    if (p.size() != t.achieved.size()) {
      throw Error(Location{path, 0, 0, ""}, "evaluation recorded " + std::to_string(p.size()) +
                                                " poses for " + std::to_string(t.achieved.size()) +
                                                " trajectory points");
    }
    t.visual_names = env->visual_names();
    t.poses = std::move(p);
  }
  return trajectories;
}

void RunRender(const RenderArgs& a) {
  const BrhpoConfig config = ReadRunConfig(a.run);
  if (a.episodes < 1) throw Error(Location{"", 0, 0, "--episodes"}, "must be >= 1");
  if (a.stride < 1) throw Error(Location{"", 0, 0, "--stride"}, "must be >= 1");
  if (a.first < 0) throw Error(Location{"", 0, 0, "--first"}, "must be >= 0");
  // Camera names are checked before an evaluation that may take minutes.
  if (!a.camera.empty()) render::ParseCameraKind(a.camera);
  if (!a.still_camera.empty()) render::ParseCameraKind(a.still_camera, "--still-camera");
  if (a.msaa != -1 && (a.msaa < 1 || a.msaa > 64)) {
    throw Error(Location{"", 0, 0, "--msaa"}, "must be in 1..64");
  }
  if (a.supersample < 1 || a.supersample > 4) {
    throw Error(Location{"", 0, 0, "--supersample"}, "must be in 1..4");
  }
  render::RenderOptions options;
  ParseSize(a.size, "--size", &options.width, &options.height);

  options.supersample = a.supersample;
  if (options.width % 2 != 0 || options.height % 2 != 0) {
    throw Error(Location{"", 0, 0, "--size"}, "video sizes must be even, got '" + a.size + "'");
  }
  const std::string out = a.out.empty() ? (fs::path(a.run) / "render.mp4").string() : a.out;
  const std::string still = (fs::path(out).parent_path() / fs::path(out).stem()).string();

  // Episodes: recorded ones (no physics) or fresh ones from a checkpoint.
  const WorldSpec spec = LoadWorldByNameOrPath(config.world);
  std::vector<Trajectory> trajectories;
  std::unique_ptr<TaskEnv> env;
  if (a.recorded) {
    trajectories = RecordedTrajectories(a.run, a.step, a.episodes);
  } else {
    const std::string ckpt = ResolveCheckpoint(a.run, a.checkpoint);
    if (a.checkpoint == "best") std::printf("best evaluated checkpoint: %s\n", ckpt.c_str());
    if (!fs::exists(ckpt)) {
      throw Error(Location{ckpt, 0, 0, ""},
                  "no checkpoint (train the run first, or pass --recorded to draw the "
                  "trajectories it recorded)");
    }
    EnvOptions env_options;
    env_options.record_poses = true;
    env = MakeEnv(spec, env_options);
    trajectories = EvaluateCheckpoint(config, ckpt, a.episodes, env.get());
  }

  for (Trajectory& t : trajectories) {
    if (a.until_success) Truncate(FirstSuccessStep(t, spec.success_radius), &t);
    Truncate(a.first, &t);
  }

  // The scene: the simulator's visuals when the trajectories carry poses, else the world alone.
  bool with_poses = true;
  for (const Trajectory& t : trajectories) with_poses = with_poses && !t.poses.empty();
  Scene base;
  if (with_poses) {
    if (!env) env = MakeEnv(spec);
    base = env->Snapshot();
  } else {
    base = render::WorldPreviewScene(spec);
  }

  // Pictures from above are maps: the training-goal region, chasm pits and the legend.
  Scene map_base = base;
  render::AddMapVisuals(spec, &map_base);
  render::MapLegendOptions legend_options;
  legend_options.grid_labels = a.grid_labels;
  render::ReplayOptions replay;
  replay.camera = a.camera.empty() ? OverviewCamera(spec) : render::ParseCameraKind(a.camera);
  replay.frame_stride = a.stride;
  replay.legend = std::make_shared<const render::MapLegend>(MakeMapLegend(spec, legend_options));
  if (a.grid_labels) replay.top_margin = render::kGridLabelMargin;
  auto scene_for = [&](CameraKind camera) -> const Scene& {
    return camera == CameraKind::kTop ? map_base : base;
  };
  auto options_for = [&](CameraKind camera, render::RenderOptions o) {
    if (camera == CameraKind::kTop) render::ApplyMapStyle(spec, &o);
    return o;
  };
  render::RenderOptions video_options = options_for(replay.camera, options);
  video_options.msaa_samples = a.msaa > 0 ? a.msaa : render::DefaultMsaa(replay.camera);
  render::SceneRenderer renderer(video_options);
  {
    render::VideoWriter video(out, options.width, options.height, a.fps);
    Progress progress("render", "frame");
    const int frames = render::WriteTrajectoryVideo(renderer, scene_for(replay.camera),
                                                    trajectories, replay, &video, progress);
    video.Close();
    std::printf("%s (%d frames, %dx%d, %s)\n", out.c_str(), frames, options.width, options.height,
                video.codec().c_str());
  }
  // Stills of whole episodes, from above by default (the paper's state-subgoal picture).
  render::ReplayOptions overview = replay;
  overview.camera = a.still_camera.empty()
                        ? OverviewCamera(spec)
                        : render::ParseCameraKind(a.still_camera, "--still-camera");
  render::RenderOptions still_options = options_for(overview.camera, options);
  still_options.supersample = std::max(a.supersample, 2);
  still_options.msaa_samples = a.msaa > 0 ? a.msaa : 4;  // one picture: the finest
  render::SceneRenderer still_renderer(still_options);
  for (size_t e = 0; e < trajectories.size(); ++e) {
    const std::string path = still + (e == 0 ? "" : "-ep" + std::to_string(e)) + ".png";
    render::WritePng(render::RenderTrajectoryFrame(still_renderer, scene_for(overview.camera),
                                                   trajectories[e], -1, overview),
                     path);
    const Trajectory& t = trajectories[e];
    std::printf("%s (episode %d: success %s, final distance %.2f)\n", path.c_str(), t.episode,
                t.success ? "yes" : "no", t.final_distance);
  }
}

}  // namespace

void RegisterRenderCommands(CLI::App& app) {
  // render RUN_DIR: a video of evaluation episodes and a still of each.
  auto rargs = std::make_shared<RenderArgs>();
  CLI::App* render_cmd = app.add_subcommand(
      "render",
      "Video of a run's evaluation episodes (from a checkpoint, or --recorded) plus a still PNG "
      "of each whole trajectory");
  render_cmd->add_option("run", rargs->run, "run directory")->required();
  render_cmd->add_option(
      "--checkpoint", rargs->checkpoint,
      "checkpoint file, or best (the best evaluation's; default: <run>/checkpoints/latest.ckpt)");
  render_cmd->add_option("--episodes", rargs->episodes, "episodes to run or draw (default 1)");
  render_cmd->add_option("--camera", rargs->camera,
                         "top, follow or fixed (default: top for mazes, fixed for arm tasks)");
  render_cmd->add_option("--still-camera", rargs->still_camera,
                         "camera of the stills (default: top for mazes, fixed for arm tasks)");
  render_cmd->add_option(
      "-o,--out", rargs->out,
      "video file, .mp4 or .avi (default <run>/render.mp4); stills go next to it "
      "as <stem>.png, <stem>-ep1.png, ...");
  render_cmd->add_flag("--recorded", rargs->recorded,
                       "draw the trajectories recorded in <run>/trajectories/ (no physics)");
  render_cmd->add_option("--step", rargs->step,
                         "with --recorded: the training step of the recording (default: newest)");
  render_cmd->add_option("--size", rargs->size, "frame size WIDTHxHEIGHT (default 640x480)");
  render_cmd->add_option("--msaa", rargs->msaa,
                         "multisample anti-aliasing samples per pixel, 1 = off (default: 1 for "
                         "the top camera, whose overlays are smoothed without it; 4 for follow "
                         "and fixed; the stills 4)");
  render_cmd->add_option(
      "--supersample", rargs->supersample,
      "render at N times the size and average down (default 1; stills at least 2)");
  render_cmd->add_option("--fps", rargs->fps, "frames per second of the video (default 25)");
  render_cmd->add_option("--stride", rargs->stride, "draw every n-th step (default 1)");
  render_cmd->add_option("--first", rargs->first,
                         "draw only the first N steps of each episode (default: all)");
  render_cmd->add_flag("--until-success", rargs->until_success,
                       "end each episode at its first successful step (as the released code "
                       "does), so the red-to-blue shading spans the way to the goal");
  render_cmd->add_flag("--grid-labels", rargs->grid_labels,
                       "in pictures from above, write the x of each column and the y of each "
                       "row along the grid's edges");
  render_cmd->callback([rargs] { RunRender(*rargs); });

  // plot RUN_DIR...: learning curves.
  auto pargs = std::make_shared<PlotArgs>();
  CLI::App* plot = app.add_subcommand(
      "plot",
      "Evaluation success and mean R (or final distance) against env steps, one line per run; "
      "runs whose "
      "config.txt differ only in the seed are averaged (mean +- standard error)");
  plot->add_option("runs", pargs->runs, "run directories (or eval.csv files)")->required();
  plot->add_option("-o,--out", pargs->out, "PNG file (default curves.png)");
  plot->add_option("--title", pargs->title, "title above the panels");
  plot->add_option("--size", pargs->size, "WIDTHxHEIGHT (default 1100x440)");
  plot->add_option("--right", pargs->right,
                   "right panel: reachability (mean R, the default) or final_distance (mean "
                   "distance to the goal at the end of the evaluation episodes)")
      ->check(CLI::IsMember({"reachability", "final_distance"}));
  plot->callback([pargs] { RunPlot(*pargs); });

  // world preview FILE: a top-down picture of a world file alone.
  auto wargs = std::make_shared<PreviewArgs>();
  CLI::App* preview =
      WorldGroup(app)->add_subcommand("preview", "Draw a world from above into a PNG");
  preview->add_option("file", wargs->world, "world file (*.yaml) or shipped world name")
      ->required();
  preview->add_option("-o,--out", wargs->out, "PNG file (default <world>-preview.png)");
  preview->add_option("--size", wargs->size, "WIDTHxHEIGHT (default 800 wide, the maze's aspect)");
  preview->add_option("--camera", wargs->camera, "top, follow or fixed (default top for mazes)");
  preview->add_flag("--grid-labels", wargs->grid_labels,
                    "write the x of each column and the y of each row along the grid's edges");
  preview->callback([wargs] { RunPreview(*wargs); });
}

}  // namespace brhpo::app
