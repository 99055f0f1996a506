// The text reports behind `brhpo world check`, `list` and `show`.
#include "worlds/loader/world_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

std::string Temp(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("brhpo_report_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(WorldReport, SummaryOfAntMazeAndAntBigMaze) {
  EXPECT_EQ(WorldSummary(LoadWorldByName("AntMaze")),
            "AntMaze: maze 5x5 cells of 8 m, robot ant.urdf, goal_dim 2, 1 eval goal, 500 steps, "
            "path to eval goals 48 m");
  EXPECT_EQ(WorldSummary(LoadWorldByName("AntBigMaze")),
            "AntBigMaze: maze 5x11 cells of 8 m, robot ant.urdf, goal_dim 2, 2 eval goals "
            "(random), 1000 steps, path to eval goals 56 m, 130 m");
  EXPECT_EQ(WorldSummary(LoadWorldByName("Pusher")),
            "Pusher: arm, table, puck, robot pusher_arm.urdf, goal_dim 3, 1 eval goal, 100 steps");
}

TEST(WorldReport, CheckPrintsOkLinesOrErrorsAndCountsFailures) {
  const std::string good = Temp("good.yaml", "robot: " + SourceRoot() +
                                                 "/worlds/AntMaze.yaml\n"  // any existing file
                                                 "layout: |\n  #####\n  #S.G#\n  #####\n");
  const std::string bad = Temp("bad.yaml", "layout: |\n  #####\n  #S.x#\n  #####\n");
  std::ostringstream out, err;
  EXPECT_EQ(CheckWorlds({good, bad}, out, err), 1);
  const std::string stem = std::filesystem::path(good).stem().string();
  EXPECT_EQ(out.str(), good + ": ok: " + stem +
                           ": maze 3x5 cells of 8 m, robot AntMaze.yaml, goal_dim 2, 1 eval "
                           "goal, 500 steps, path to eval goals 16 m\n");
  EXPECT_EQ(err.str(), bad +
                           ":3:6: error: layout: unknown cell character 'x' (expected '#' wall, "
                           "'.' free, 'S' start, '~' chasm, a block letter declared under "
                           "'blocks', or a goal letter 'A'-'Z')\n");

  // A missing robot file is an error of `check`, though the file parses.
  const std::string no_robot =
      Temp("norobot.yaml", "robot: nowhere/x.urdf\nlayout: |\n  ###\n  #S#\n  #G#\n  ###\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(CheckWorlds({no_robot, "NoSuchWorld"}, out2, err2), 2);
  EXPECT_EQ(out2.str(), "");
  EXPECT_NE(err2.str().find(no_robot + ":1:8: error: robot.urdf: robot file not found: "
                                       "'nowhere/x.urdf'"),
            std::string::npos);
  EXPECT_NE(err2.str().find("error: no shipped world named 'NoSuchWorld'"), std::string::npos);
  for (const std::string& p : {good, bad, no_robot}) std::filesystem::remove(p);
}

TEST(WorldReport, ListHasOneLinePerShippedWorld) {
  std::ostringstream out;
  EXPECT_EQ(ListWorlds(out), 0);
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 9);
  EXPECT_NE(text.find("AntMaze        maze  U maze, S = 8; reach (0, 16)"), std::string::npos);
  EXPECT_NE(text.find("Reacher3D      arm   "), std::string::npos);
}

TEST(WorldReport, TextPreviewDrawsTheGridWithCoordinates) {
  const std::string text = TextPreview(LoadWorldByName("AntPush"));
  EXPECT_NE(text.find("y=     -8  #####\n"
                      "y=      0  #.S##\n"
                      "y=      8  #.B.#\n"
                      "y=     16  ##G##\n"
                      "y=     24  #####\n"
                      "x of columns 0..4: -16 to 16 step 8\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("block B: centre (0, 8, 2), half-size (4, 4, 2), axes xy, mass 0.5 kg, "
                      "friction 0.1, damping 0.5 N s/m, x unlimited, y unlimited\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("evaluation goals (cycle): (0, 19)\n"), std::string::npos);
  const std::string arm = TextPreview(LoadWorldByName("Reacher3D"));
  EXPECT_NE(arm.find("training goals: normal mean (0, 0.25, 0) sigma (0.1, 0.1, 0.1)"),
            std::string::npos)
      << arm;
  EXPECT_EQ(text.find("training starts"), std::string::npos) << text;
  WorldSpec anywhere = LoadWorldByName("AntPush");
  anywhere.train_starts = StartSampling::kFreeCells;
  const std::string free = TextPreview(anywhere);
  // Five floor cells: S and the one beside it, the two beside the block, the goal cell G (not
  // the block's).
  EXPECT_NE(free.find("training starts: any of 5 floor cells, at its centre (evaluation starts "
                      "at S)\n"),
            std::string::npos)
      << free;
}

}  // namespace
}  // namespace brhpo
