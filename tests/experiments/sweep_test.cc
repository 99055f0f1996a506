// The sweep file: the cells it plans, their names and commands, and located errors.
#include "experiments/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "experiments/slurm.h"
#include "experiments/sweep_status.h"

namespace brhpo::experiments {
namespace {

using ::testing::HasSubstr;

Sweep Load(const std::string& text, const SweepChecks& checks = {}) {
  return LoadSweepFromString(text, "s.yaml", "", checks);
}

// The message of the error loading text throws ("" when it loads).
std::string ErrorOf(const std::string& text, const SweepChecks& checks = {}) {
  try {
    Load(text, checks);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Sweep, PlansWorldsAlgosSeedsAndGridInOrder) {
  const Sweep s = Load(R"(name: demo
out: runs/demo
steps: 3000
algos: [brhpo, sac]
seeds: [1, 2]
set: {threads: 1, eval_every: 500}
worlds:
  - PointMaze
  - world: AntMazeSmall
    steps: 1M
    algos: brhpo
    seeds: 1-3
    set: {eval_every: 25000}
    grid: {k: [10, 20]}
)");
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.out, "runs/demo");
  ASSERT_EQ(s.runs.size(), 4u + 6u);
  EXPECT_EQ(s.runs[0].name, "PointMaze-brhpo-s1");
  EXPECT_EQ(s.runs[1].name, "PointMaze-brhpo-s2");
  EXPECT_EQ(s.runs[2].name, "PointMaze-sac-s1");
  EXPECT_EQ(s.runs[4].name, "AntMazeSmall-brhpo-k=10-s1");
  EXPECT_EQ(s.runs[9].name, "AntMazeSmall-brhpo-k=20-s3");
  EXPECT_EQ(s.runs[0].dir, "runs/demo/PointMaze-brhpo-s1");
  EXPECT_EQ(s.runs[0].steps, 3000);
  EXPECT_EQ(s.runs[4].steps, 1000000);
  // The world's set replaces the top-level value of the same key and keeps the others.
  const std::vector<std::pair<std::string, std::string>> sets{
      {"threads", "1"}, {"eval_every", "25000"}, {"k", "10"}};
  EXPECT_EQ(s.runs[4].sets, sets);
  EXPECT_EQ(s.runs[2].TrainArgs(),
            (std::vector<std::string>{"train", "--world", "PointMaze", "--algo", "sac", "--seed",
                                      "1", "--steps", "3000", "--set", "threads=1", "--set",
                                      "eval_every=500", "--out", "runs/demo/PointMaze-sac-s1"}));
  EXPECT_EQ(s.runs[2].ResumeArgs(),
            (std::vector<std::string>{"train", "--resume", "runs/demo/PointMaze-sac-s1", "--steps",
                                      "3000"}));
}

TEST(Sweep, DefaultsAndOverride) {
  const Sweep s = LoadSweepFromString("steps: 100\nworlds: [worlds/PointMaze.yaml]\n",
                                      "dir/my_sweep.yaml", "/tmp/o");
  EXPECT_EQ(s.name, "my_sweep");  // the file's stem
  EXPECT_EQ(s.out, "/tmp/o");
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.runs[0].name, "PointMaze-brhpo-s1");  // algos [brhpo], seeds [1]
  EXPECT_EQ(s.runs[0].world, "worlds/PointMaze.yaml");
  const Sweep t = LoadSweepFromString("steps: 100\nworlds: [PointMaze]\n", "x/y.yaml");
  EXPECT_EQ(t.out, "runs/y");
}

TEST(Sweep, LocatedErrors) {
  EXPECT_EQ(ErrorOf("steps: 10\nworld: [PointMaze]\n"),
            "s.yaml:2:1: error: world: unknown key (did you mean 'worlds'?) (expected one of: "
            "name, out, steps, algos, seeds, set, grid, worlds, slurm)");
  EXPECT_EQ(ErrorOf("steps: ten\nworlds: [PointMaze]\n"),
            "s.yaml:1:8: error: steps: expected a whole number, got 'ten'");
  EXPECT_EQ(ErrorOf("steps: 10\nseeds: [1, 2, 1]\nworlds: [PointMaze]\n"),
            "s.yaml:2:15: error: seeds: seed 1 is given twice");
  EXPECT_EQ(ErrorOf("steps: 10\nworlds: []\n"),
            "s.yaml:2:9: error: worlds: expected a non-empty list of worlds, got a list");
  EXPECT_EQ(ErrorOf("worlds: [PointMaze]\n"),
            "s.yaml:1:10: error: worlds[0].steps: no budget: give steps: here or at the top of "
            "the file");
  EXPECT_EQ(ErrorOf("steps: 10\nworlds:\n  - world: PointMaze\n    stepz: 5\n"),
            "s.yaml:4:5: error: worlds[0].stepz: unknown key (did you mean 'steps'?) (expected "
            "one of: world, steps, algos, seeds, set, grid)");
  EXPECT_EQ(ErrorOf("steps: 10\nset: {seed: 3}\nworlds: [PointMaze]\n"),
            "s.yaml:2:7: error: set.seed: is a sweep dimension: give it as "
            "worlds/algos/seeds/steps, not in set");
  EXPECT_EQ(ErrorOf("steps: 10\nworlds: [PointMaze, PointMaze]\n"),
            "s.yaml:2:21: error: worlds[1].world: run 'PointMaze-brhpo-s1' is planned twice (the "
            "same world, algo, settings and seed)");
  EXPECT_THAT(ErrorOf("steps: 10\nworlds: [PointMaze\n"),
              HasSubstr("s.yaml:3:1: error: not valid YAML"));
  EXPECT_EQ(ErrorOf("steps: 10\ngrid: {k: []}\nworlds: [PointMaze]\n"),
            "s.yaml:2:11: error: grid.k: expected a non-empty list of values, got a list");
  EXPECT_EQ(ErrorOf("steps: 10\nslurm: {cpus_per_task: 0}\nworlds: [PointMaze]\n"),
            "s.yaml:2:24: error: slurm.cpus_per_task: must be in 1..1024, got '0'");
  EXPECT_EQ(ErrorOf("steps: 10\nseeds: 5-2\nworlds: [PointMaze]\n"),
            "s.yaml:2:8: error: seeds: the range '5-2' must go up, by at most 10000 seeds");
}

TEST(Sweep, ChecksFromTheCallerAreLocated) {
  SweepChecks checks;
  checks.setting = [](const std::string& key, const std::string& value, const Location& where) {
    if (key == "algo" && value != "brhpo" && value != "sac") throw Error(where, "unknown algo");
    if (key == "k" && value == "0") throw Error(where, "must be positive");
  };
  checks.world = [](const std::string& world, const Location& where) {
    if (world != "PointMaze") throw Error(where, "no such world");
  };
  EXPECT_EQ(ErrorOf("steps: 10\nalgos: [brhpo, sack]\nworlds: [PointMaze]\n", checks),
            "s.yaml:2:16: error: algos: unknown algo");
  EXPECT_EQ(ErrorOf("steps: 10\ngrid: {k: [10, 0]}\nworlds: [PointMaze]\n", checks),
            "s.yaml:2:16: error: grid.k: must be positive");
  EXPECT_EQ(ErrorOf("steps: 10\nworlds: [PointMaze, Nowhere]\n", checks),
            "s.yaml:2:21: error: worlds[1].world: no such world");
}

TEST(Sweep, PlanListsEveryRunAndTheTotal) {
  const Sweep s = Load("out: o\nsteps: 200\nseeds: [1, 2]\nworlds: [PointMaze]\n");
  const std::string plan = FormatPlan(s);
  EXPECT_THAT(plan, HasSubstr("PointMaze-brhpo-s2"));
  EXPECT_THAT(plan, HasSubstr("brhpo train --world PointMaze --algo brhpo --seed 2 --steps 200 "
                              "--out o/PointMaze-brhpo-s2"));
  EXPECT_THAT(plan, HasSubstr("2 runs, 400 env steps in all, into o/"));
}

TEST(Slurm, ScriptHasOneArrayTaskPerRunResumeAndSignal) {
  const Sweep s = Load(R"(name: arr
out: /tmp/arr
steps: 300
seeds: [1, 2]
worlds: [PointMaze]
slurm: {time: "01:00:00", mem: 2G, signal_seconds: 120, max_parallel: 1, partition: debug}
)");
  const std::string script = SlurmScript(s, "/opt/brhpo");
  EXPECT_THAT(script, HasSubstr("#SBATCH --job-name=arr\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --array=0-1%1\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --signal=B:TERM@120\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --requeue\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --time=01:00:00\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --mem=2G\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --partition=debug\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --output=/tmp/arr/logs/slurm-%A_%a.log\n"));
  EXPECT_THAT(script, HasSubstr("brhpo='/opt/brhpo'\n"));
  EXPECT_THAT(script, HasSubstr("  1)\n    run='/tmp/arr/PointMaze-brhpo-s2' steps=300\n"));
  EXPECT_THAT(script, HasSubstr("exec \"$brhpo\" train --resume \"$run\" --steps \"$steps\"\n"));
  EXPECT_THAT(script, HasSubstr("'--seed' '2' '--steps' '300' '--out' "
                                "'/tmp/arr/PointMaze-brhpo-s2') ;;"));
}

TEST(Slurm, ParsesSqueueLinesAndPendingRanges) {
  const std::vector<QueuedTask> t =
      ParseSqueue("77_1|RUNNING\n77_[0,2-4%2]|PENDING\nnot a line\n78|RUNNING\n");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[0].job_id, "77");
  EXPECT_EQ(t[0].index, 1);
  EXPECT_EQ(t[0].state, "RUNNING");
  EXPECT_EQ(t[1].index, 0);
  EXPECT_EQ(t[2].index, 2);
  EXPECT_EQ(t[4].index, 4);
  EXPECT_EQ(t[4].state, "PENDING");
}

}  // namespace
}  // namespace brhpo::experiments
