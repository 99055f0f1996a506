// BestCheckpoint / ResolveCheckpoint: which checkpoint `--checkpoint best` picks from eval.csv,
// and the refusals of a run directory that cannot answer. ReadRunConfig,
// ReadRecordedTrajectories and FindEvalLog: what `brhpo render` and `brhpo plot` read of a run.
#include "agent/brhpo/run_directory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/trajectory.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;

class BestCheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brhpo_best_ckpt_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "checkpoints");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Eval(const std::string& text) { std::ofstream(dir_ / "eval.csv") << text; }
  std::string Ckpt(const std::string& step) {
    const fs::path p = dir_ / "checkpoints" / ("step_" + step + ".ckpt");
    std::ofstream(p) << "x";
    return p.string();
  }
  std::string Message() {
    try {
      BestCheckpoint(dir_.string());
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

constexpr const char* kHeader =
    "step,episodes,success,success_final,final_distance,return,reachability,wall_s\n";

TEST_F(BestCheckpointTest, HighestFinalSuccessThenSuccessThenLowestDistanceThenLater) {
  const std::string c50 = Ckpt("000000050"), c100 = Ckpt("000000100"), c150 = Ckpt("000000150");
  Eval(std::string(kHeader) +
       "50,10,0.5,0.5,3.0,-1,0.9,1\n"
       "75,10,1.0,1.0,0.1,-1,0.9,1\n"  // best, but no checkpoint at step 75
       "100,10,0.9,0.9,2.0,-1,0.9,1\n"
       "150,10,0.9,0.9,2.5,-1,0.9,1\n");
  EXPECT_EQ(BestCheckpoint(dir_.string()), c100);
  Eval(std::string(kHeader) +
       "50,10,0.9,0.9,2.0,-1,0.9,1\n"
       "100,10,0.9,0.9,2.0,-1,0.9,1\n"
       "150,10,0.2,0.2,1.0,-1,0.9,1\n");
  EXPECT_EQ(BestCheckpoint(dir_.string()), c100);  // the tie goes to the later step
  // success_final (the paper's measure) counts before success at any step.
  Eval(std::string(kHeader) +
       "50,10,1.0,0.2,1.0,-1,0.9,1\n"
       "100,10,0.6,0.6,2.0,-1,0.9,1\n"
       "150,10,0.9,0.4,1.5,-1,0.9,1\n");
  EXPECT_EQ(BestCheckpoint(dir_.string()), c100);
  EXPECT_EQ(ResolveCheckpoint(dir_.string(), "best"), c100);
  EXPECT_EQ(ResolveCheckpoint(dir_.string(), ""), dir_.string() + "/checkpoints/latest.ckpt");
  EXPECT_EQ(ResolveCheckpoint(dir_.string(), "my.ckpt"), "my.ckpt");
}

TEST_F(BestCheckpointTest, RefusalsNameTheFileAndLine) {
  const std::string csv = (dir_ / "eval.csv").string();
  EXPECT_EQ(Message(), csv + ": error: cannot open the run's evaluations");
  Eval("step,episodes,success\n");
  EXPECT_EQ(Message(), csv +
                           ":1: error: success_final: missing column in the header "
                           "'step,episodes,success'");
  Eval(std::string(kHeader) + "50,10,0.5\n");
  EXPECT_EQ(Message(), csv + ":2: error: expected 8 fields like the header, got 3");
  Eval(std::string(kHeader) + "50,10,half,0.5,3.0,-1,0.9,1\n");
  EXPECT_EQ(Message(), csv + ":2:7: error: success: expected a number, got 'half'");
  Eval(std::string(kHeader) + "nan,10,0.5,0.5,3.0,-1,0.9,1\n");
  EXPECT_EQ(Message(), csv + ":2:1: error: step: expected a whole number of env steps");
  Eval(std::string(kHeader) + "50,10,0.5,0.5,3.0,-1,0.9,1\n");
  EXPECT_EQ(Message(), csv +
                           ": error: no numbered checkpoint at an evaluated step "
                           "(checkpoints/step_N.ckpt are written every checkpoint_every steps)");
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(BestCheckpointTest, ReadRunConfigReadsConfigTxtOntoTheDefaults) {
  const std::string run = dir_.string();
  EXPECT_EQ(ErrorOf([&] { ReadRunConfig(run + "/missing"); }),
            run + "/missing: error: no such run directory");
  EXPECT_EQ(ErrorOf([&] { ReadRunConfig(run); }),
            run + ": error: not a run directory (no config.txt)");
  std::ofstream(dir_ / "config.txt") << "world = PointMaze\nalgo = sac\nseed = 7\nk = 12\n";
  const BrhpoConfig c = ReadRunConfig(run);
  EXPECT_EQ(c.world, "PointMaze");
  EXPECT_EQ(c.algo, Algo::kSac);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.k, 12);
  EXPECT_EQ(c.batch_size, BrhpoConfig{}.batch_size);  // not in the file: the default
  std::ofstream(dir_ / "config.txt") << "k = ten\n";
  EXPECT_NE(ErrorOf([&] { ReadRunConfig(run); }).find("config.txt:1"), std::string::npos);
}

TEST_F(BestCheckpointTest, RecordedTrajectoriesOfTheNewestOrAGivenStepByEpisode) {
  const std::string run = dir_.string();
  const std::string folder = run + "/trajectories";
  EXPECT_EQ(ErrorOf([&] { ReadRecordedTrajectories(run, -1); }),
            folder + ": error: no recorded trajectories (train records them at each evaluation)");
  fs::create_directories(folder);
  EXPECT_EQ(ErrorOf([&] { ReadRecordedTrajectories(run, -1); }),
            folder + ": error: no *.json trajectories");
  // Written as the trainer names them; episode 10 sorts before 2 by name, not by episode.
  for (int64_t step : {100, 200}) {
    for (int ep : {2, 10, 0}) {
      Trajectory t;
      t.train_step = step;
      t.episode = ep;
      t.goal_dim = 2;
      t.desired_goal = Eigen::Vector2f(1, 1);
      t.achieved = {Eigen::Vector2f(0, 0)};
      WriteTrajectory(
          t, folder + "/step_" + std::to_string(step) + "_ep" + std::to_string(ep) + ".json");
    }
  }
  std::ofstream(folder + "/notes.txt") << "not a trajectory";
  std::vector<Trajectory> newest = ReadRecordedTrajectories(run, -1);
  ASSERT_EQ(newest.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(newest[i].train_step, 200);
  EXPECT_EQ(newest[0].episode, 0);
  EXPECT_EQ(newest[1].episode, 2);
  EXPECT_EQ(newest[2].episode, 10);
  const std::vector<Trajectory> older = ReadRecordedTrajectories(run, 100, 2);
  ASSERT_EQ(older.size(), 2u);  // at most 2, the first episodes
  EXPECT_EQ(older[0].train_step, 100);
  EXPECT_EQ(older[1].episode, 2);
  EXPECT_EQ(ErrorOf([&] { ReadRecordedTrajectories(run, 150); }),
            folder + ": error: --step: no trajectory recorded at step 150");
  // A window of steps (`brhpo subtasks --from --to`): by step, then by episode.
  const std::vector<Trajectory> all = ReadRecordedTrajectoriesBetween(run, 0, -1);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[0].train_step, 100);
  EXPECT_EQ(all[2].episode, 10);
  EXPECT_EQ(all[3].train_step, 200);
  EXPECT_EQ(all[3].episode, 0);
  EXPECT_EQ(ReadRecordedTrajectoriesBetween(run, 150, -1).size(), 3u);
  EXPECT_EQ(ReadRecordedTrajectoriesBetween(run, 0, 100).size(), 3u);
  EXPECT_EQ(ErrorOf([&] { ReadRecordedTrajectoriesBetween(run, 300, 400); }),
            folder + ": error: --from: no trajectory recorded at steps 300 to 400");
}

// `brhpo eval --record` on a run directory copied without its trajectories/ folder.
TEST_F(BestCheckpointTest, WriteTrajectoriesCreatesAMissingFolder) {
  BrhpoConfig config;
  config.world = "PointMaze";
  { RunDirectory::Create(dir_.string(), config); }
  fs::remove_all(dir_ / "trajectories");
  EvalResult eval;
  eval.train_step = 300;
  Trajectory t;
  t.task = "PointMaze";
  t.algo = "brhpo";
  t.goal_dim = 2;
  t.episode = 1;
  t.desired_goal = Eigen::Vector2f(1, 2);
  t.achieved.push_back(Eigen::Vector2f(0, 0));
  eval.trajectories.push_back(t);
  RunDirectory::Open(dir_.string()).WriteTrajectories(eval);
  EXPECT_TRUE(fs::exists(dir_ / "trajectories" / "step_000000300_ep1.json"));
}

TEST_F(BestCheckpointTest, FindEvalLogOfARunAFileAndNeither) {
  const std::string run = dir_.string();
  EXPECT_EQ(ErrorOf([&] { FindEvalLog(run); }),
            run + ": error: no eval.csv (is this a run directory?)");
  EXPECT_EQ(ErrorOf([&] { FindEvalLog(run + "/none.csv"); }),
            run + "/none.csv: error: no such run directory or eval.csv file");
  Eval(kHeader);
  // A folder with eval.csv and no config.txt, and the file itself: known by the path alone.
  EvalLog bare = FindEvalLog(run + "/");
  EXPECT_EQ(bare.eval_csv, run + "/eval.csv");
  EXPECT_EQ(bare.world, run + "/");
  EXPECT_TRUE(bare.algo.empty());
  EXPECT_TRUE(bare.config.empty());
  EXPECT_EQ(FindEvalLog(run + "/./eval.csv").world, run + "/eval.csv");  // lexically normal
  // A run: its world's stem, algo name and every config key the algorithm reads (noreg: all
  // but lambda1).
  std::ofstream(dir_ / "config.txt") << "world = worlds/PointMaze.yaml\nalgo = noreg\n";
  const EvalLog log = FindEvalLog(run);
  EXPECT_EQ(log.eval_csv, run + "/eval.csv");
  EXPECT_EQ(log.world, "PointMaze");
  EXPECT_EQ(log.algo, "noreg");
  ASSERT_EQ(log.config.size(), ConfigKeys().size() - 1);
  for (const auto& kv : log.config) EXPECT_NE(kv.first, "lambda1");
  EXPECT_EQ(log.config.front(),
            std::make_pair(ConfigKeys().front(),
                           GetConfigValue(ReadRunConfig(run), ConfigKeys().front())));
}

}  // namespace
}  // namespace brhpo
