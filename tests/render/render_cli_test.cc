// `brhpo world preview`, `brhpo plot` and `brhpo render` run as a user runs them, on shipped
// worlds and synthetic run directories; outputs reopened and checked.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "common/trajectory.h"
#include "tests/support/run_captured.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;

using brhpo::testing::CliRun;

CliRun Brhpo(const std::string& args) {
  return brhpo::testing::RunCaptured(std::string(BRHPO_BINARY) + " " + args);
}

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("brhpo_render_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// A run directory as the trainer leaves it: config.txt and eval.csv (success rising to `top`).
fs::path FakeRun(const std::string& name, int seed, double top, const std::string& extra = "") {
  const fs::path run = TempDir(name);
  WriteText(run / "config.txt",
            "world = PointMaze\nalgo = brhpo\nseed = " + std::to_string(seed) + "\n" + extra);
  std::string csv =
      "step,episodes,success,success_final,final_distance,return,reachability,wall_s\n";
  for (int i = 0; i <= 5; ++i) {
    csv += std::to_string(10000 * i) + ",10," + std::to_string(top * i / 5.0) + ",0,2,-100,0.4,1\n";
  }
  WriteText(run / "eval.csv", csv);
  return run;
}

TEST(RenderCli, WorldPreviewWritesAPicture) {
  const fs::path out = TempDir("preview") / "pointmaze.png";
  const CliRun run = Brhpo("world preview PointMaze -o " + out.string());
  ASSERT_EQ(run.code, 0) << run.output;
  const cv::Mat image = cv::imread(out.string());
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 800);
  EXPECT_GT(image.rows, 100);
  EXPECT_NE(run.output.find("pointmaze.png"), std::string::npos);
}

// A maze written as a new user would, start at the top left of the grid and goal at the bottom
// right: the picture shows them there (row 0 at the top), with or without grid labels.
TEST(RenderCli, WorldPreviewShowsTheGridAsWritten) {
  const fs::path dir = TempDir("orientation");
  WriteText(dir / "corner.yaml",
            "cell_size: 4\nlayout: |\n  #######\n  #S....#\n  #.###.#\n  #.#..G#\n  #######\n");
  for (const std::string flags : {"", " --grid-labels"}) {
    SCOPED_TRACE(flags);
    const fs::path out = dir / "corner.png";
    const CliRun run = Brhpo("world preview " + (dir / "corner.yaml").string() +
                             " --size 350x350 -o " + out.string() + flags);
    ASSERT_EQ(run.code, 0) << run.output;
    const cv::Mat image = cv::imread(out.string());  // BGR
    ASSERT_EQ(image.cols, 350);
    // Centres of the yellow start pad and of the green goal (pad and marker), in pixels.
    cv::Point2d start(0, 0), goal(0, 0);
    int n_start = 0, n_goal = 0;
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        const cv::Vec3b c = image.at<cv::Vec3b>(y, x);
        const int b = c[0], g = c[1], r = c[2];
        if (r > 180 && g > 150 && b < 90) {
          start += cv::Point2d(x, y);
          ++n_start;
        } else if (g > r + 40 && g > b + 40) {
          goal += cv::Point2d(x, y);
          ++n_goal;
        }
      }
    }
    ASSERT_GT(n_start, 20);
    ASSERT_GT(n_goal, 20);
    start /= n_start;
    goal /= n_goal;
    // Four columns and two rows apart, as in the file: right of and below the start.
    EXPECT_GT(goal.x - start.x, 100) << start << " " << goal;
    EXPECT_GT(goal.y - start.y, 50) << start << " " << goal;
    EXPECT_NEAR((goal.x - start.x) / (goal.y - start.y), 2.0, 0.2) << start << " " << goal;
  }
}

TEST(RenderCli, WorldPreviewOfAMissingFileIsOneClearError) {
  const CliRun run = Brhpo("world preview /nonexistent/maze.yaml -o /tmp/x.png");
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.output.find("/nonexistent/maze.yaml"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("error"), std::string::npos) << run.output;
}

TEST(RenderCli, PlotAveragesSeedsOfOneConfig) {
  const fs::path a = FakeRun("seed1", 1, 1.0);
  const fs::path b = FakeRun("seed2", 2, 0.5);
  const fs::path out = TempDir("plot") / "curves.png";
  const CliRun run = Brhpo("plot " + a.string() + " " + b.string() + " -o " + out.string());
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("2 runs in 1 groups"), std::string::npos) << run.output;
  const cv::Mat image = cv::imread(out.string());
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1100);
  EXPECT_NE(run.output.find("PointMaze brhpo (2 seeds): 2 runs"), std::string::npos) << run.output;
}

TEST(RenderCli, PlotKeepsRunsOfDifferentConfigsApart) {
  const fs::path a = FakeRun("k20_seed1", 1, 1.0, "k = 20\n");
  const fs::path b = FakeRun("k20_seed2", 2, 0.8, "k = 20\nsteps = 20000\n");
  const fs::path c = FakeRun("k10_seed1", 1, 0.5, "k = 10\n");
  const fs::path out = TempDir("plot_apart") / "curves.png";
  const CliRun run =
      Brhpo("plot " + a.string() + " " + b.string() + " " + c.string() + " -o " + out.string());
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("3 runs in 2 groups"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("PointMaze brhpo k=20 (2 seeds): 2 runs"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("PointMaze brhpo k=10: 1 run"), std::string::npos) << run.output;
}

TEST(RenderCli, PlotErrorsNameTheRunAndTheLine) {
  const CliRun missing = Brhpo("plot /nonexistent/run -o /tmp/x.png");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.output.find("/nonexistent/run: error: no such run directory"),
            std::string::npos)
      << missing.output;
  const fs::path bad = FakeRun("bad", 1, 1.0);
  WriteText(bad / "eval.csv",
            "step,episodes,success,success_final,final_distance,return,reachability,wall_s\n"
            "0,10,zero,0,2,-100,0.4,1\n");
  const CliRun run = Brhpo("plot " + bad.string() + " -o /tmp/x.png");
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.output.find("eval.csv:2:6: error: success: expected a number, got 'zero'"),
            std::string::npos)
      << run.output;
}

TEST(RenderCli, RenderRecordedTrajectoriesWithoutPhysics) {
  const fs::path run = FakeRun("recorded", 1, 1.0);
  fs::create_directories(run / "trajectories");
  Trajectory t;
  t.task = "PointMaze";
  t.algo = "brhpo";
  t.train_step = 50000;
  t.goal_dim = 2;
  t.desired_goal = Eigen::Vector2f(0, 8);
  for (int i = 0; i <= 40; ++i) {
    const float u = i / 40.0f;
    t.achieved.push_back(u < 0.5f ? Eigen::Vector2f(16 * u, 0)
                                  : Eigen::Vector2f(8, 16 * (u - 0.5f)));
  }
  for (int s = 0; s < 40; s += 10) {
    SubtaskRecord r;
    r.start_step = s;
    r.end_step = s + 10;
    r.subgoal = t.achieved[static_cast<size_t>(s + 10)];
    r.reachability = 0.3f;
    t.subtasks.push_back(r);
  }
  WriteTrajectory(t, (run / "trajectories" / "step_000050000_ep0.json").string());
  t.train_step = 40000;  // an older recording, not drawn by default
  WriteTrajectory(t, (run / "trajectories" / "step_000040000_ep0.json").string());

  const fs::path out = TempDir("recorded_out") / "replay.mp4";
  const CliRun r =
      Brhpo("render " + run.string() + " --recorded --size 320x240 --msaa 1 --supersample 2 " +
            "--stride 2 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  cv::VideoCapture video(out.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  cv::Mat frame;
  while (video.read(frame)) {
    EXPECT_EQ(frame.cols, 320);
    EXPECT_EQ(frame.rows, 240);
    ++frames;
  }
  EXPECT_EQ(frames, 21);  // steps 0, 2, ..., 40
  EXPECT_NE(r.output.find("render: frame 21/21"), std::string::npos) << r.output;  // progress
  const cv::Mat still = cv::imread((out.parent_path() / "replay.png").string());
  ASSERT_FALSE(still.empty());
  EXPECT_EQ(still.cols, 320);
}

// --until-success ends the drawing at the first step within PointMaze's success radius (2.5).
TEST(RenderCli, UntilSuccessEndsAtTheFirstSuccessfulStep) {
  const fs::path run = FakeRun("until_success", 1, 1.0);
  fs::create_directories(run / "trajectories");
  Trajectory t;
  t.task = "PointMaze";
  t.train_step = 1000;
  t.goal_dim = 2;
  t.desired_goal = Eigen::Vector2f(8, 0);
  t.success = true;
  // x = 0.4 i: 8 - 0.4 i <= 2.5 first at i = 14.
  for (int i = 0; i <= 40; ++i) t.achieved.push_back(Eigen::Vector2f(0.4f * i, 0));
  WriteTrajectory(t, (run / "trajectories" / "step_000001000_ep0.json").string());
  const fs::path out = TempDir("until_success_out") / "episode.mp4";
  const CliRun r = Brhpo("render " + run.string() +
                         " --recorded --until-success --size 160x120 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  cv::VideoCapture video(out.string(), cv::CAP_FFMPEG);
  int frames = 0;
  cv::Mat frame;
  while (video.read(frame)) ++frames;
  EXPECT_EQ(frames, 15);  // steps 0..14
}

TEST(RenderCli, RenderErrorsAreClear) {
  const CliRun missing = Brhpo("render /nonexistent/run");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.output.find("/nonexistent/run: error: no such run directory"),
            std::string::npos)
      << missing.output;
  const fs::path run = FakeRun("untrained", 1, 1.0);
  const CliRun untrained = Brhpo("render " + run.string());
  EXPECT_EQ(untrained.code, 1);
  EXPECT_NE(untrained.output.find("no checkpoint"), std::string::npos) << untrained.output;
  const CliRun unrecorded = Brhpo("render " + run.string() + " --recorded");
  EXPECT_EQ(unrecorded.code, 1);
  EXPECT_NE(unrecorded.output.find("no recorded trajectories"), std::string::npos)
      << unrecorded.output;
  const CliRun camera = Brhpo("render " + run.string() + " --recorded --camera sideways");
  EXPECT_EQ(camera.code, 1);
  EXPECT_NE(camera.output.find("--camera: unknown camera 'sideways'"), std::string::npos)
      << camera.output;
  // Checked before the checkpoint is looked for (an evaluation may take minutes).
  const CliRun still = Brhpo("render " + run.string() + " --still-camera up");
  EXPECT_EQ(still.code, 1);
  EXPECT_NE(still.output.find("--still-camera: unknown camera 'up'"), std::string::npos)
      << still.output;
  const CliRun msaa = Brhpo("render " + run.string() + " --recorded --msaa 0");
  EXPECT_EQ(msaa.code, 1);
  EXPECT_NE(msaa.output.find("--msaa: must be in 1..64"), std::string::npos) << msaa.output;
}

// Train a few steps, then render from the checkpoint: evaluation with physics, recorded poses.
TEST(RenderCliSmoke, RenderFromACheckpoint) {
  const fs::path run = TempDir("trained") / "run";
  const CliRun train = Brhpo(
      "train --world PointMaze --steps 600 --seed 3 --set eval_episodes=1 --set hidden_width=32 "
      "--set batch_size=32 --set low_replay=20000 --out " +
      run.string());
  ASSERT_EQ(train.code, 0) << train.output;
  const fs::path out = run / "episode.mp4";
  const CliRun r =
      Brhpo("render " + run.string() + " --size 160x120 --stride 25 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  cv::VideoCapture video(out.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  cv::Mat frame;
  while (video.read(frame)) ++frames;
  EXPECT_GE(frames, 2);
  // As many frames as the command reports, and progress of the evaluation and the render.
  EXPECT_NE(r.output.find("episode.mp4 (" + std::to_string(frames) + " frames, 160x120"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("evaluate: step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("render: frame "), std::string::npos) << r.output;
  EXPECT_FALSE(cv::imread((run / "episode.png").string()).empty());
  // Another run's checkpoint (seed 5's run, this run's file) is refused, both seeds named.
  const fs::path other = TempDir("other");
  WriteText(other / "config.txt", "world = PointMaze\nalgo = brhpo\nseed = 5\n");
  const CliRun foreign =
      Brhpo("render " + other.string() + " --checkpoint " +
            (run / "checkpoints" / "latest.ckpt").string() + " -o " + (other / "x.mp4").string());
  EXPECT_EQ(foreign.code, 1) << foreign.output;
  EXPECT_NE(foreign.output.find("seed is 3 in the file, 5 in this run"), std::string::npos)
      << foreign.output;
  EXPECT_FALSE(fs::exists(other / "x.mp4"));
}

}  // namespace
}  // namespace brhpo
