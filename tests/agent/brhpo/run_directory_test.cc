// BestCheckpoint / ResolveCheckpoint: which checkpoint `--checkpoint best` picks from eval.csv,
// and the refusals of a run directory that cannot answer.
#include "agent/brhpo/run_directory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"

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

}  // namespace
}  // namespace brhpo
