// Rendering benchmarks: `brhpo bench render` measures frames per second of the headless
// renderer at 640x480 on a real task scene (the simulator's snapshot of a world, default
// AntMaze, with a 500-step trajectory overlay and caption), for rendering alone and for
// rendering plus video encoding (H.264 where available). As in `brhpo render`, frame i draws the
// trajectory up to step i (its overlay rebuilt each frame), so consecutive frames differ and the
// encoder has real work.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "bench/bench.h"
#include "common/rng.h"
#include "common/trajectory.h"
#include "render/camera.h"
#include "render/overlay.h"
#include "render/scene_renderer.h"
#include "render/video_writer.h"
#include "sim/tasks/make_env.h"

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

void RunRenderBenchmark(const Options& opt, Report& report) {
  const std::string world = opt.world.empty() ? "AntMaze" : opt.world;
  const int width = static_cast<int>(opt.Param("width", 640.0));
  const int height = static_cast<int>(opt.Param("height", 480.0));
  const int msaa = static_cast<int>(opt.Param("msaa", 4.0));

  // The scene of a real task after a reset.
  auto env = MakeEnv(world);
  Rng rng(1);
  ResetResult reset;
  env->Reset(rng, GoalMode::kEval, &reset);
  const Scene scene = env->Snapshot();
  constexpr int kSteps = 500;
  const Trajectory trajectory = SyntheticTrajectory(scene, kSteps);
  auto frame_overlay = [&](int i) {
    return render::TrajectoryOverlay(trajectory, 1 + i % kSteps, scene.floor_height + 0.05f);
  };

  render::RenderOptions options;
  options.width = width;
  options.height = height;
  options.msaa_samples = msaa;
  render::SceneRenderer renderer(options);
  const render::Camera camera = render::MakeCamera(render::CameraKind::kTop, scene, width, height);
  report.Line("render: " + world + " (" + std::to_string(scene.visuals.size()) + " visuals) at " +
              std::to_string(width) + "x" + std::to_string(height) + ", " + std::to_string(msaa) +
              "x MSAA, " + renderer.gl_renderer());
  report.Note("gl_renderer", renderer.gl_renderer());
  report.Note("world", world);

  // Rendering alone (frame read back into memory), after one warm-up frame.
  render::Image frame;
  render::Overlay overlay = frame_overlay(0);
  renderer.Render(scene, camera, &overlay, &frame);
  int frames = 0;
  double start = NowSeconds();
  while (NowSeconds() - start < opt.seconds || frames < 5) {
    overlay = frame_overlay(frames);
    renderer.Render(scene, camera, &overlay, &frame);
    ++frames;
  }
  report.Figure("render_fps", frames / (NowSeconds() - start), "frames/s");

  // Rendering and encoding into a video file.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("brhpo_bench_render_" + std::to_string(::getpid()) + ".mp4"))
                               .string();
  {
    render::VideoWriter video(path, width, height, 30.0);
    frames = 0;
    start = NowSeconds();
    while (NowSeconds() - start < opt.seconds || frames < 5) {
      overlay = frame_overlay(frames);
      renderer.Render(scene, camera, &overlay, &frame);
      video.Write(frame);
      ++frames;
    }
    video.Close();
    const double elapsed = NowSeconds() - start;
    report.Figure("render_encode_fps", frames / elapsed, "frames/s");
    report.Note("codec", video.codec());
    const double bytes = static_cast<double>(std::filesystem::file_size(path));
    report.Figure("video_kib_per_frame", bytes / 1024.0 / frames, "KiB");
  }
  std::filesystem::remove(path);
}

}  // namespace

void RegisterRenderBenchmarks() {
  Register(Benchmark{"render",
                     "frames/s of the OSMesa renderer at 640x480 on a task scene, alone and with "
                     "video encoding (--world, --set width=/height=/msaa=)",
                     RunRenderBenchmark});
}

}  // namespace brhpo::bench
