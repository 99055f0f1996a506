// Rendering benchmarks: `brhpo bench render` measures frames per second of the headless
// renderer at 640x480 on a real task scene (the simulator's snapshot of a world, default
// AntMaze, seen from above as `brhpo render` draws it: map visuals, legend, a 500-step
// trajectory overlay), for rendering alone and for rendering plus video encoding (H.264 where
// available, the file closed). As in `brhpo render`, frame i draws the trajectory up to step i,
// and the robot's visuals move along it, so consecutive frames differ and the encoder has real
// work. The comparator, in the same run, is the renderer with the settings that were the
// defaults before (4x MSAA, encoding in the rendering thread, everything drawn every frame).
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "bench/bench.h"
#include "common/rng.h"
#include "common/trajectory.h"
#include "render/camera.h"
#include "render/map_legend.h"
#include "render/overlay.h"
#include "render/scene_renderer.h"
#include "render/video_writer.h"
#include "render/world_scene.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::bench {
namespace {

// A spiral from the start towards the goal, with a subtask every 20 steps.
Trajectory SyntheticTrajectory(const Scene& scene, int steps) {
  Trajectory t;
  t.task = "bench";
  t.goal_dim = 2;
  const Eigen::Vector3f c = scene.bounds.center();
  const float r = 0.35f * scene.bounds.sizes().head<2>().minCoeff();
  for (int i = 0; i <= steps; ++i) {
    const float u = static_cast<float>(i) / static_cast<float>(steps);
    t.achieved.push_back(
        Eigen::Vector2f(c.x() + r * u * std::cos(12.0f * u), c.y() + r * u * std::sin(12.0f * u)));
  }
  for (int s = 0; s < steps; s += 20) {
    SubtaskRecord sub;
    sub.start_step = s;
    sub.end_step = std::min(s + 20, steps);
    sub.subgoal = t.achieved[static_cast<size_t>(sub.end_step)];
    t.subtasks.push_back(sub);
  }
  return t;
}

// User and system time of this process, every thread, s.
double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// One configuration of the renderer and the video writer.
struct Setting {
  std::string name;
  int msaa = 1;
  bool background_encoding = true;
  bool cache_path = true;
  bool cache_static = true;
};

struct Rates {
  double render_fps = 0.0;
  double encode_fps = 0.0;
  // Processor time of the whole process (every thread: llvmpipe's, the encoder's) per frame,
  // ms; less sensitive to other load on a shared machine than the frame rates.
  double render_cpu_ms = 0.0;
  double encode_cpu_ms = 0.0;
  double kib_per_frame = 0.0;
  std::string codec;
};

// Frames/s of `setting`, alone and with encoding, each for `seconds` (at least 5 frames).
Rates Measure(const Setting& setting, const Scene& scene, const Trajectory& trajectory, int steps,
              int width, int height, double seconds,
              const std::shared_ptr<const render::MapLegend>& legend, std::string* gl_renderer) {
  render::RenderOptions options;
  options.width = width;
  options.height = height;
  options.msaa_samples = setting.msaa;
  options.cache_path = setting.cache_path;
  options.cache_static = setting.cache_static;
  render::SceneRenderer renderer(options);
  *gl_renderer = renderer.gl_renderer();
  const render::Camera camera = render::MakeCamera(render::CameraKind::kTop, scene, width, height);
  auto overlay_of = [&](int i) {
    render::Overlay o =
        render::TrajectoryOverlay(trajectory, 1 + i % steps, scene.floor_height + 0.05f);
    o.legend = legend;
    return o;
  };
  // The robot walks along the path: its visuals (named "robot/link") move every frame, as in
  // a video of an episode; walls, floor and the goal stay.
  Scene moving = scene;
  auto scene_of = [&](int i) -> const Scene& {
    const Eigen::VectorXf& p = trajectory.achieved[static_cast<size_t>(1 + i % steps)];
    const Eigen::Vector3f shift(p(0) - trajectory.achieved[0](0), p(1) - trajectory.achieved[0](1),
                                0.0f);
    for (size_t k = 0; k < scene.visuals.size(); ++k) {
      if (scene.visuals[k].name.find('/') == std::string::npos) continue;
      moving.visuals[k].pose = scene.visuals[k].pose;
      moving.visuals[k].pose.pretranslate(shift);
    }
    return moving;
  };
  Rates rates;
  // Rendering alone (frame read back into memory), after one warm-up frame.
  render::Image frame;
  render::Overlay overlay = overlay_of(0);
  renderer.Render(scene_of(0), camera, &overlay, &frame);
  int frames = 0;
  double start = NowSeconds();
  double cpu = ProcessCpuSeconds();
  while (NowSeconds() - start < seconds || frames < 5) {
    overlay = overlay_of(frames);
    renderer.Render(scene_of(frames), camera, &overlay, &frame);
    ++frames;
  }
  rates.render_fps = frames / (NowSeconds() - start);
  rates.render_cpu_ms = 1000.0 * (ProcessCpuSeconds() - cpu) / frames;

  // Rendering and encoding into a video file, closing included.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("brhpo_bench_render_" + std::to_string(::getpid()) + ".mp4"))
                               .string();
  {
    render::VideoWriter video(path, width, height, 30.0, setting.background_encoding);
    frames = 0;
    start = NowSeconds();
    cpu = ProcessCpuSeconds();
    while (NowSeconds() - start < seconds || frames < 5) {
      overlay = overlay_of(frames);
      renderer.Render(scene_of(frames), camera, &overlay, &frame);
      video.Write(frame);
      ++frames;
    }
    video.Close();
    rates.encode_fps = frames / (NowSeconds() - start);
    rates.encode_cpu_ms = 1000.0 * (ProcessCpuSeconds() - cpu) / frames;
    rates.codec = video.codec();
    rates.kib_per_frame = static_cast<double>(std::filesystem::file_size(path)) / 1024.0 / frames;
  }
  std::filesystem::remove(path);
  return rates;
}

void RunRenderBenchmark(const Options& opt, Report& report) {
  const std::string world = opt.world.empty() ? "AntMaze" : opt.world;
  const int width = static_cast<int>(opt.Param("width", 640.0));
  const int height = static_cast<int>(opt.Param("height", 480.0));
  const int msaa =
      static_cast<int>(opt.Param("msaa", render::DefaultMsaa(render::CameraKind::kTop)));

  // The scene of a real task after a reset, drawn as `brhpo render` draws it from above: with
  // the map's visuals and legend.
  const WorldSpec spec = LoadWorldByNameOrPath(world);
  auto env = MakeEnv(spec);
  Rng rng(1);
  ResetResult reset;
  env->Reset(rng, GoalMode::kEval, &reset);
  Scene scene = env->Snapshot();
  render::AddMapVisuals(spec, &scene);
  const auto legend = std::make_shared<const render::MapLegend>(render::MakeMapLegend(spec));
  constexpr int kSteps = 500;
  const Trajectory trajectory = SyntheticTrajectory(scene, kSteps);

  // The comparator, measured in the same run: the settings before the defaults changed (4x
  // MSAA, encoding in the rendering thread, walls, floor and path drawn anew every frame); then
  // the defaults (or --set msaa=N).
  const Setting before{"4x MSAA, encode inline, everything drawn every frame", 4, false, false,
                       false};
  const Setting now{std::to_string(msaa) +
                        "x MSAA, encode in background, static layer and path kept between frames",
                    msaa, true, true, true};
  std::string gl_renderer;
  report.Line("render: " + world + " (" + std::to_string(scene.visuals.size()) + " visuals) at " +
              std::to_string(width) + "x" + std::to_string(height) + ", top camera, " +
              std::to_string(kSteps) + "-step path with map legend");
  // --set compare=0 skips the comparator (to profile the defaults alone).
  const bool compare = opt.Param("compare", 1.0) != 0.0;
  const Rates old_rates = compare ? Measure(before, scene, trajectory, kSteps, width, height,
                                            opt.seconds, legend, &gl_renderer)
                                  : Rates{};
  const Rates new_rates =
      Measure(now, scene, trajectory, kSteps, width, height, opt.seconds, legend, &gl_renderer);
  report.Line("  comparator: " + before.name);
  report.Figure("before_render_fps", old_rates.render_fps, "frames/s");
  report.Figure("before_render_encode_fps", old_rates.encode_fps, "frames/s");
  report.Figure("before_render_cpu_ms", old_rates.render_cpu_ms, "ms/frame");
  report.Figure("before_render_encode_cpu_ms", old_rates.encode_cpu_ms, "ms/frame");
  report.Line("  defaults: " + now.name);
  report.Figure("render_fps", new_rates.render_fps, "frames/s");
  report.Figure("render_encode_fps", new_rates.encode_fps, "frames/s");
  report.Figure("render_cpu_ms", new_rates.render_cpu_ms, "ms/frame");
  report.Figure("render_encode_cpu_ms", new_rates.encode_cpu_ms, "ms/frame");
  report.Figure("video_kib_per_frame", new_rates.kib_per_frame, "KiB");
  report.Figure("render_speedup", new_rates.render_fps / old_rates.render_fps, "x");
  report.Figure("render_encode_speedup", new_rates.encode_fps / old_rates.encode_fps, "x");
  report.Figure("render_encode_cpu_ratio", old_rates.encode_cpu_ms / new_rates.encode_cpu_ms, "x");
  report.Note("gl_renderer", gl_renderer);
  report.Note("codec", new_rates.codec);
  report.Note("world", world);
}

}  // namespace

void RegisterRenderBenchmarks() {
  Register(Benchmark{"render",
                     "frames/s of the OSMesa renderer at 640x480 on a task scene, alone and with "
                     "video encoding, against the old settings (--world, --set "
                     "width=/height=/msaa=/compare=0)",
                     RunRenderBenchmark});
}

}  // namespace brhpo::bench
