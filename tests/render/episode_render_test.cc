// render/episode_render.h and ParseImageSize (render/image.h): the checks `brhpo render` makes
// before any episode, and the video and stills of two synthetic PointMaze episodes, with and
// without the simulator's scene.
#include "render/episode_render.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.h"
#include "render/image.h"
#include "render/world_scene.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::render {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const EpisodeRenderOptions& o) {
  try {
    CheckEpisodeRenderOptions(o);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ParseImageSize, WidthByHeightWithinTheRenderersBounds) {
  int w = 0, h = 0;
  ParseImageSize("640x480", "--size", &w, &h);
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  ParseImageSize("16X8192", "--size", &w, &h);
  EXPECT_EQ(w, 16);
  EXPECT_EQ(h, 8192);
  for (const char* bad :
       {"640", "640x", "x480", "640x480x2", "640*480", "15x100", "100x8193", "-640x480", ""}) {
    SCOPED_TRACE(bad);
    try {
      ParseImageSize(bad, "--size", &w, &h);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("error: --size: expected WIDTHxHEIGHT (16..8192), got '") + bad + "'");
    }
  }
  EXPECT_EQ(w, 16);  // left alone by the refusals
}

TEST(CheckEpisodeRenderOptions, NamesTheFlagOfEachBadValue) {
  EpisodeRenderOptions o;
  EXPECT_EQ(ErrorOf(o), "no error");
  o.camera = "sideways";
  EXPECT_EQ(ErrorOf(o),
            "error: --camera: unknown camera 'sideways' (expected one of top, follow, fixed)");
  o = {};
  o.still_camera = "up";
  EXPECT_EQ(ErrorOf(o),
            "error: --still-camera: unknown camera 'up' (expected one of top, "
            "follow, fixed)");
  o = {};
  for (int msaa : {0, -2, kMaxMsaaSamples + 1}) {
    o.msaa = msaa;
    EXPECT_EQ(ErrorOf(o), "error: --msaa: must be in 1..64") << msaa;
  }
  o.msaa = kMaxMsaaSamples;
  EXPECT_EQ(ErrorOf(o), "no error");
  o = {};
  o.supersample = kMaxSupersample;  // the renderer's bound, 8
  EXPECT_EQ(ErrorOf(o), "no error");
  o.supersample = kMaxSupersample + 1;
  EXPECT_EQ(ErrorOf(o), "error: --supersample: must be in 1..8");
  o = {};
  o.stride = 0;
  EXPECT_EQ(ErrorOf(o), "error: --stride: must be >= 1");
  o = {};
  o.first = -1;
  EXPECT_EQ(ErrorOf(o), "error: --first: must be >= 0");
  o = {};
  o.size = "321x240";
  EXPECT_EQ(ErrorOf(o), "error: --size: video sizes must be even, got '321x240'");
  o.size = "big";
  EXPECT_EQ(ErrorOf(o), "error: --size: expected WIDTHxHEIGHT (16..8192), got 'big'");
}

// Two episodes along PointMaze's corridor, the second reaching the goal (0, 8) at step 30.
std::vector<Trajectory> Episodes() {
  std::vector<Trajectory> out;
  for (int e = 0; e < 2; ++e) {
    Trajectory t;
    t.task = "PointMaze";
    t.episode = e;
    t.goal_dim = 2;
    t.desired_goal = Eigen::Vector2f(0, 8);
    t.success = e == 1;
    t.final_distance = e == 1 ? 0.0f : 8.0f;
    for (int i = 0; i <= 40; ++i) {
      const float u = std::min(i, 30) / 30.0f;
      t.achieved.push_back(e == 1 ? Eigen::Vector2f(0, 8 * u) : Eigen::Vector2f(8 * u, 0));
    }
    t.subtasks.push_back({0, 20, Eigen::Vector2f(4, 4), 0.5f});
    t.subtasks.push_back({20, 40, Eigen::Vector2f(0, 8), 0.1f});
    out.push_back(t);
  }
  return out;
}

std::string Report(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  return text;
}

TEST(RenderEpisodes, AVideoAndAStillOfEachEpisode) {
  const fs::path dir =
      fs::temp_directory_path() / ("brhpo_episode_render_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const WorldSpec spec = LoadWorldByNameOrPath("PointMaze");
  EpisodeRenderOptions o;
  o.video = (dir / "ep.mp4").string();
  o.size = "96x64";
  o.stride = 10;
  // The first episode never succeeds and is drawn whole: steps 0, 10, ..., 40. The second ends
  // at its first step within PointMaze's success radius 2.5 (8 - 8 i / 30 <= 2.5 from i = 21):
  // steps 0, 10, 20 and the last, 21.
  o.until_success = true;
  int asked = 0;
  const auto simulator_scene = [&] {
    ++asked;
    return Scene{};
  };
  std::FILE* report = std::tmpfile();
  ASSERT_NE(report, nullptr);
  // No poses: the world alone, the simulator's scene not asked for.
  RenderEpisodes(spec, Episodes(), simulator_scene, o, report);
  EXPECT_EQ(asked, 0);
  const std::string text = Report(report);
  std::fclose(report);
  EXPECT_EQ(text.rfind(o.video + " (9 frames, 96x64, ", 0), 0u) << text;
  EXPECT_NE(
      text.find((dir / "ep.png").string() + " (episode 0: success no, final distance 8.00)\n"),
      std::string::npos)
      << text;
  EXPECT_NE(
      text.find((dir / "ep-ep1.png").string() + " (episode 1: success yes, final distance 0.00)\n"),
      std::string::npos)
      << text;
  EXPECT_TRUE(fs::exists(dir / "ep.mp4"));
  for (const char* still : {"ep.png", "ep-ep1.png"}) {
    const Image image = ReadImage((dir / still).string());
    EXPECT_EQ(image.width, 96) << still;
    EXPECT_EQ(image.height, 64) << still;
  }
  // With every visual's pose per step: drawn over the simulator's scene, asked for once.
  std::vector<Trajectory> posed = Episodes();
  for (Trajectory& t : posed) {
    t.visual_names = {"ball"};
    for (const Eigen::VectorXf& p : t.achieved) t.poses.push_back({p[0], p[1], 0.5f, 1, 0, 0, 0});
  }
  const auto with_ball = [&] {
    ++asked;
    Scene scene = WorldPreviewScene(spec);
    SceneVisual ball;
    ball.name = "ball";
    ball.kind = ShapeKind::kSphere;
    ball.radius = 0.5f;
    scene.visuals.push_back(ball);
    return scene;
  };
  o.video = (dir / "posed.mp4").string();
  RenderEpisodes(spec, posed, with_ball, o, stdout);
  EXPECT_EQ(asked, 1);
  EXPECT_TRUE(fs::exists(dir / "posed.png"));
  // A scene without the visuals named is an error, not a silent picture.
  o.video = (dir / "unnamed.mp4").string();
  EXPECT_THROW(RenderEpisodes(spec, posed, simulator_scene, o, stdout), Error);

  // A bad option is refused before anything is written.
  o.video = (dir / "bad.mp4").string();
  o.msaa = 0;
  EXPECT_THROW(RenderEpisodes(spec, Episodes(), nullptr, o, stdout), Error);
  EXPECT_FALSE(fs::exists(dir / "bad.mp4"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace brhpo::render
