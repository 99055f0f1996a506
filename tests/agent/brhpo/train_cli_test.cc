// Smoke: `brhpo train` / `brhpo eval` on PointMaze (real Bullet world) as a user runs them: a
// complete run directory, evaluation of its checkpoint, resume, SIGTERM with a checkpoint, and
// refusal of bad config keys.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tests/support/run_captured.h"
#include "tests/support/temp_path.h"

namespace {

namespace fs = std::filesystem;

using brhpo::testing::CliRun;

CliRun Brhpo(const std::string& args) {
  return brhpo::testing::RunCaptured(std::string(BRHPO_BINARY) + " " + args);
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// Small networks and batches: the point is the plumbing, not learning.
const char* kFast =
    "--world PointMaze --seed 3 --set start_steps=300 --set eval_every=500 --set eval_episodes=2 "
    "--set hidden_width=32 --set batch_size=32 --set low_replay=20000 --set threads=1 "
    "--set checkpoint_every=500";

TEST(TrainCli, WritesACompleteRunThatEvalAndResumeRead) {
  const std::string out = brhpo::testing::UniqueTempPath("cli_run");
  fs::remove_all(out);
  const CliRun train = Brhpo(std::string("train ") + kFast + " --steps 1000 --out " + out);
  ASSERT_EQ(train.code, 0) << train.output;
  // Not a terminal: plain progress lines, the last one at the end of the run.
  EXPECT_NE(train.output.find("[train] step 1000/1000"), std::string::npos) << train.output;
  EXPECT_NE(train.output.find("steps/s  ETA"), std::string::npos) << train.output;
  EXPECT_NE(train.output.find("mean R"), std::string::npos) << train.output;
  for (const char* f : {"config.txt", "train.csv", "eval.csv", "checkpoints/latest.ckpt",
                        "checkpoints/step_000000500.ckpt", "checkpoints/step_000001000.ckpt",
                        "trajectories/step_000001000_ep0.json"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f << "\n" << train.output;
  }
  const auto eval_rows = Lines(out + "/eval.csv");
  ASSERT_EQ(eval_rows.size(), 3u) << train.output;
  EXPECT_EQ(eval_rows[0].rfind("step,episodes,success_final,success,final_distance,return,"
                               "reachability",
                               0),
            0u);
  EXPECT_EQ(Lines(out + "/train.csv").size(), 3u);  // header + two 500-step episodes

  // `brhpo eval` of the last checkpoint reproduces the training run's last evaluation: every
  // metric, compared as numbers (the CSV's shortest round-trip text against the JSON's).
  const CliRun eval = Brhpo("eval " + out + " --json");
  ASSERT_EQ(eval.code, 0) << eval.output;
  const nlohmann::json j = nlohmann::json::parse(eval.output);
  EXPECT_EQ(j.at("step").get<int64_t>(), 1000);
  std::vector<std::string> header, row;
  {
    std::istringstream h(eval_rows[0]), r(eval_rows[2]);
    for (std::string f; std::getline(h, f, ',');) header.push_back(f);
    for (std::string f; std::getline(r, f, ',');) row.push_back(f);
  }
  ASSERT_EQ(header.size(), row.size());
  for (const char* name :
       {"success_final", "success", "final_distance", "return", "reachability", "r_to_success"}) {
    const size_t c =
        static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    ASSERT_LT(c, header.size()) << name;
    EXPECT_FLOAT_EQ(j.at(name).get<float>(), std::stof(row[c]))
        << name << ": " << eval.output << " vs " << eval_rows[2];
  }
  const CliRun eval_old = Brhpo("eval " + out + " --checkpoint " + out +
                                "/checkpoints/step_000000500.ckpt --episodes 1");
  EXPECT_EQ(eval_old.code, 0) << eval_old.output;
  EXPECT_NE(eval_old.output.find("step 500"), std::string::npos) << eval_old.output;

  // `--goal` (repeatable, taken in turn) and `--start` replace the world's evaluation goals and
  // start; a start in the goal's ball succeeds at once. Bad points are refused, naming them.
  const CliRun moved =
      Brhpo("eval " + out + " --goal 8,8 --goal 0,8 --start 0,7 --episodes 2 --json");
  ASSERT_EQ(moved.code, 0) << moved.output;
  const nlohmann::json m = nlohmann::json::parse(moved.output);
  EXPECT_EQ(m.at("start"), nlohmann::json::parse("[0.0, 7.0]"));
  ASSERT_EQ(m.at("by_goal").size(), 2u) << moved.output;
  EXPECT_EQ(m.at("by_goal")[0].at("goal"), nlohmann::json::parse("[8.0, 8.0]"));
  EXPECT_EQ(m.at("by_goal")[0].at("episodes"), 1);
  EXPECT_EQ(m.at("by_goal")[1].at("episodes"), 1);
  EXPECT_EQ(m.at("by_goal")[1].at("success"), 1.0) << moved.output;  // it starts 1 m from (0, 8)
  const CliRun text = Brhpo("eval " + out + " --start 8,8 --episodes 1");
  EXPECT_EQ(text.code, 0) << text.output;
  EXPECT_NE(text.output.find("eval from (8, 8)"), std::string::npos) << text.output;
  for (const auto& [flags, message] : std::vector<std::pair<std::string, std::string>>{
           {"--start 4,4",
            "eval start: (4, 4) is not on the floor of PointMaze (cell (2, 2) at "
            "(4, 4): wall)"},
           {"--goal 4,4", "--goal: '4,4' is not on the floor of PointMaze"},
           {"--goal 1,2,3", "--goal: '1,2,3': PointMaze's goal has 2 numbers, got 3"},
           {"--start 1,y",
            "--start: '1,y': expected finite numbers separated by commas (x,y), "
            "got 'y'"}}) {
    const CliRun bad = Brhpo("eval " + out + " " + flags + " --episodes 1");
    EXPECT_EQ(bad.code, 1) << flags << ": " << bad.output;
    EXPECT_NE(bad.output.find(message), std::string::npos) << flags << ": " << bad.output;
  }

  // `brhpo qmap`: the high level's critic over a grid of subgoals at one state, walls marked:
  // from (8, 3) the maze's outer wall at x >= 10 is the grid's last two columns in every row.
  const CliRun qmap = Brhpo("qmap " + out + " --start 8,3 --goal 0,8 --cells 7");
  ASSERT_EQ(qmap.code, 0) << qmap.output;
  EXPECT_NE(qmap.output.find("for the goal (0, 8): its critic's min Q over 7 x 7 relative "
                             "subgoals, (-3, -3) to (3, 3), 1 x 1 apart"),
            std::string::npos)
      << qmap.output;
  EXPECT_NE(qmap.output.find("the policy asks for ("), std::string::npos) << qmap.output;
  size_t rows = 0;
  for (size_t at = qmap.output.find(" # #\n"); at != std::string::npos;
       at = qmap.output.find(" # #\n", at + 1)) {
    ++rows;
  }
  EXPECT_EQ(rows, 7u) << qmap.output;
  EXPECT_NE(qmap.output.find("    +0.0 "), std::string::npos) << qmap.output;
  EXPECT_NE(qmap.output.find(" R "), std::string::npos) << qmap.output;
  const CliRun two = Brhpo("qmap " + out + " --goal 0,8 --goal 8,8");
  EXPECT_EQ(two.code, 1) << two.output;
  EXPECT_NE(two.output.find("--goal: qmap maps one goal, got 2"), std::string::npos) << two.output;

  // `brhpo subtasks`: the recorded evaluation episodes' subtasks, grouped (PointMaze's radius).
  const CliRun subtasks = Brhpo("subtasks " + out + " --from 1000");
  ASSERT_EQ(subtasks.code, 0) << subtasks.output;
  EXPECT_NE(subtasks.output.find("recorded evaluation episodes, steps 1000 to 1000"),
            std::string::npos)
      << subtasks.output;
  EXPECT_NE(subtasks.output.find("start in the goal ball"), std::string::npos) << subtasks.output;
  // PointMaze is a maze: the second table names the cells the episodes ended in.
  EXPECT_NE(subtasks.output.find("episodes ended in"), std::string::npos) << subtasks.output;
  EXPECT_NE(subtasks.output.find("cell ("), std::string::npos) << subtasks.output;
  const CliRun none = Brhpo("subtasks " + out + " --from 5000");
  EXPECT_EQ(none.code, 1) << none.output;
  EXPECT_NE(none.output.find("--from: no trajectory recorded at steps 5000 to the end"),
            std::string::npos)
      << none.output;

  // The resolved config reads back through --config.
  const std::string again = out + "_again";
  fs::remove_all(again);
  const CliRun from_config =
      Brhpo("train --config " + out + "/config.txt --steps 500 --out " + again);
  EXPECT_EQ(from_config.code, 0) << from_config.output;

  // Resume with a larger budget continues from step 1000.
  const CliRun resume = Brhpo("train --resume " + out + " --steps 1500");
  ASSERT_EQ(resume.code, 0) << resume.output;
  EXPECT_NE(resume.output.find("at step 1000 of 1500"), std::string::npos) << resume.output;
  EXPECT_EQ(Lines(out + "/train.csv").size(), 4u);
  EXPECT_EQ(Lines(out + "/eval.csv").size(), 4u);
}

// Ctrl-C (SIGINT) and SIGTERM both finish the episode, write a checkpoint and exit 0.
void StopWithSignalWritesACheckpoint(int sig, const std::string& name) {
  const std::string out = brhpo::testing::UniqueTempPath("cli_" + name);
  fs::remove_all(out);
  const pid_t pid = fork();
  if (pid < 0) FAIL() << "fork failed";
  if (pid == 0) {
    const std::string args = std::string(kFast) + " --steps 1000000 --out " + out;
    const std::string cmd =
        "exec " + std::string(BRHPO_BINARY) + " train " + args + " > " + out + ".log 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the first episode is in train.csv, then stop it.
  for (int i = 0; i < 600 && Lines(out + "/train.csv").size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream log_file(out + ".log");
  const std::string log((std::istreambuf_iterator<char>(log_file)), {});
  if (!WIFEXITED(status)) FAIL() << "killed by a signal\n" << log;
  EXPECT_EQ(WEXITSTATUS(status), 0) << log;
  EXPECT_NE(log.find("interrupted at step"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(out + "/checkpoints/latest.ckpt")) << log;
  const CliRun eval = Brhpo("eval " + out + " --episodes 1");
  EXPECT_EQ(eval.code, 0) << eval.output;
  // And the run resumes from that checkpoint and trains on to a larger budget: two more
  // 500-step episodes in train.csv, ending at the new budget.
  const auto rows = Lines(out + "/train.csv");
  ASSERT_GE(rows.size(), 2u);
  const long stopped = std::stol(rows.back().substr(0, rows.back().find(',')));
  const long budget = stopped + 1000;
  const CliRun resume = Brhpo("train --resume " + out + " --steps " + std::to_string(budget));
  ASSERT_EQ(resume.code, 0) << resume.output;
  EXPECT_NE(resume.output.find("resuming " + out + " at step " + std::to_string(stopped) + " of " +
                               std::to_string(budget)),
            std::string::npos)
      << resume.output;
  const auto after = Lines(out + "/train.csv");
  EXPECT_EQ(after.size(), rows.size() + 2);
  EXPECT_EQ(std::stol(after.back().substr(0, after.back().find(','))), budget);
  const auto evals = Lines(out + "/eval.csv");
  EXPECT_EQ(std::stol(evals.back().substr(0, evals.back().find(','))), budget);
}

// One writer per run: a --resume of a run that is still training is refused (exit 1, the holder's
// pid named); once the first process is gone, even by SIGKILL, the lock is free.
TEST(TrainCli, ASecondWriterOfARunningRunIsRefused) {
  const std::string out = brhpo::testing::UniqueTempPath("cli_lock");
  fs::remove_all(out);
  const pid_t pid = fork();
  if (pid < 0) FAIL() << "fork failed";
  if (pid == 0) {
    const std::string cmd = "exec " + std::string(BRHPO_BINARY) + " train " + kFast +
                            " --steps 1000000 --out " + out + " > " + out + ".log 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 600 && Lines(out + "/train.csv").size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const CliRun second = Brhpo("train --resume " + out + " --steps 2000000");
  EXPECT_EQ(second.code, 1) << second.output;
  EXPECT_NE(second.output.find("another brhpo train (pid " + std::to_string(pid) + ")"),
            std::string::npos)
      << second.output;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(out + "/checkpoints/latest.ckpt") ||
              fs::exists(out + "/checkpoints/step_000000500.ckpt"));
  const CliRun after = Brhpo("train --resume " + out + " --steps 1500");
  EXPECT_EQ(after.code, 0) << after.output;
  EXPECT_NE(after.output.find("resuming"), std::string::npos) << after.output;
}

// `brhpo eval RUN --checkpoint FILE` refuses a checkpoint that another run wrote: another seed,
// or a config that changes how the agent acts (here k), both values named.
TEST(TrainCli, EvalRefusesACheckpointOfAnotherRun) {
  const std::string a = brhpo::testing::UniqueTempPath("cli_eval_a");
  const std::string b = brhpo::testing::UniqueTempPath("cli_eval_b");
  const std::string c = brhpo::testing::UniqueTempPath("cli_eval_c");
  for (const std::string& d : {a, b, c}) fs::remove_all(d);
  const std::string fast = std::string(kFast) + " --steps 500 --set eval_episodes=1";
  ASSERT_EQ(Brhpo("train " + fast + " --out " + a).code, 0);
  std::string other_seed = fast;
  other_seed.replace(other_seed.find("--seed 3"), 8, "--seed 4");
  ASSERT_EQ(Brhpo("train " + other_seed + " --out " + b).code, 0);
  ASSERT_EQ(Brhpo("train " + fast + " --set k=5 --out " + c).code, 0);

  const CliRun seed = Brhpo("eval " + a + " --checkpoint " + b + "/checkpoints/latest.ckpt");
  EXPECT_EQ(seed.code, 1) << seed.output;
  EXPECT_NE(seed.output.find(b + "/checkpoints/latest.ckpt: error: trainer: seed is 4 in the "
                                 "file, 3 in this run"),
            std::string::npos)
      << seed.output;
  const CliRun k = Brhpo("eval " + a + " --checkpoint " + c + "/checkpoints/latest.ckpt");
  EXPECT_EQ(k.code, 1) << k.output;
  EXPECT_NE(k.output.find("trainer: k is 5 in the file, 10 in this run"), std::string::npos)
      << k.output;
  EXPECT_EQ(Brhpo("eval " + a + " --episodes 1").code, 0);
  for (const std::string& d : {a, b, c}) fs::remove_all(d);
}

TEST(TrainCli, SigtermWritesACheckpointAndExitsCleanly) {
  StopWithSignalWritesACheckpoint(SIGTERM, "sigterm");
}

TEST(TrainCli, SigintWritesACheckpointAndExitsCleanly) {
  StopWithSignalWritesACheckpoint(SIGINT, "sigint");
}

TEST(TrainCli, RefusesBadKeysAndValues) {
  const CliRun typo = Brhpo("train --world PointMaze --set lamda1=2 --out /nonexistent/x");
  EXPECT_EQ(typo.code, 1);
  EXPECT_NE(typo.output.find("lamda1: unknown config key (did you mean 'lambda1'?)"),
            std::string::npos)
      << typo.output;
  const CliRun value = Brhpo("train --world PointMaze --set k=ten --out /nonexistent/x");
  EXPECT_EQ(value.code, 1);
  EXPECT_NE(value.output.find("k: 'ten' is not an integer"), std::string::npos) << value.output;
  const CliRun algo = Brhpo("train --world PointMaze --algo hiro --out /nonexistent/x");
  EXPECT_EQ(algo.code, 1);
  EXPECT_NE(algo.output.find("unknown algorithm 'hiro'"), std::string::npos) << algo.output;
  const CliRun resume = Brhpo("train --resume /nonexistent/run");
  EXPECT_EQ(resume.code, 1);
  EXPECT_NE(resume.output.find("not a run directory"), std::string::npos) << resume.output;
}

}  // namespace

namespace {
// `brhpo train` without --world trains the paper's headline task, AntMaze.
TEST(TrainCli, NoWorldTrainsAntMaze) {
  const std::string out = brhpo::testing::UniqueTempPath("cli_default_world");
  fs::remove_all(out);
  const CliRun train = Brhpo(
      "train --steps 1 --set start_steps=500 --set eval_episodes=1 --set record_episodes=0 "
      "--set hidden_width=16 --set batch_size=16 --set low_replay=1000 --set high_replay=100 "
      "--set threads=1 --out " +
      out);
  ASSERT_EQ(train.code, 0) << train.output;
  EXPECT_NE(train.output.find("training brhpo on AntMaze"), std::string::npos) << train.output;
  const auto config = Lines(out + "/config.txt");
  EXPECT_NE(std::find(config.begin(), config.end(), "world = AntMaze"), config.end());
  EXPECT_NE(std::find(config.begin(), config.end(), "k = 20"), config.end());
  EXPECT_EQ(Lines(out + "/train.csv").size(), 2u);  // one 500-step episode
}
}  // namespace
