// `brhpo report`'s reading, grouping and figures on run directories written here by hand.
#include "experiments/report.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "experiments/run_state.h"
#include "tests/support/temp_path.h"

namespace brhpo::experiments {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::UniqueTempPath("report");
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // A run directory: config.txt with these keys (and k = 10 unless given), eval.csv with
  // (step, success_final, success) rows.
  std::string Run(const std::string& name, const std::string& world, const std::string& algo,
                  int seed, const std::vector<std::array<double, 3>>& rows, int64_t steps = 300,
                  const std::string& extra = "k = 10\n") {
    const fs::path dir = fs::path(root_) / name;
    fs::create_directories(dir);
    std::ofstream(dir / "config.txt")
        << "# brhpo resolved configuration\nworld = " << world << "\nalgo = " << algo
        << "\nseed = " << seed << "\nsteps = " << steps << "\nthreads = 1\n"
        << extra;
    std::ofstream eval(dir / "eval.csv");
    eval << "step,episodes,success_final,success,final_distance,return,reachability,wall_s\n";
    for (const auto& r : rows) {
      eval << r[0] << ",10," << r[1] << "," << r[2] << ",1.5,-3," << (algo == "sac" ? "nan" : "0.9")
           << ",1\n";
    }
    return dir.string();
  }

  std::string root_;
};

TEST_F(ReportTest, ScoreIsTheMeanOfTheLastThreeEvaluations) {
  const RunResult r = ReadRunResult(
      Run("a", "PointMaze", "brhpo", 1, {{100, 0, 1}, {200, 1, 1}, {300, 0.5, 1}, {400, 0.3, 0}}));
  const RunScore s = ScoreRun(r);
  EXPECT_DOUBLE_EQ(s.final_success, (1 + 0.5 + 0.3) / 3);
  EXPECT_DOUBLE_EQ(s.any_success, 2.0 / 3);
  EXPECT_DOUBLE_EQ(s.first_solved, 200);
  EXPECT_DOUBLE_EQ(s.reachability, 0.9);
  EXPECT_TRUE(r.finished());  // 400 >= steps 300
  EXPECT_EQ(r.world, "PointMaze");
  // Without train.csv: no wall time. With one (its last line half-written, as while a run
  // writes it): the last complete row's wall_s and step.
  EXPECT_TRUE(std::isnan(r.wall_s));
  const fs::path dir = fs::path(root_) / "a";
  std::ofstream(dir / "train.csv")
      << "step,episode,wall_s,steps_per_s\n500,1,10.5,47\n1000,2,21,48\n15";
  const RunResult with_train = ReadRunResult(dir.string());
  EXPECT_DOUBLE_EQ(with_train.wall_s, 21);
  EXPECT_EQ(with_train.train_step, 1000);
  // No r_to_success column (runs before 2026-12-24): NaN. With one, the mean of the last three
  // evaluations that have it (a resumed run's older rows are empty).
  EXPECT_TRUE(std::isnan(s.r_to_success));
  std::ofstream(dir / "eval.csv")
      << "step,episodes,success_final,success,final_distance,return,reachability,r_to_success,"
         "wall_s\n100,10,0,1,1.5,-3,0.9,,1\n200,10,1,1,1.5,-3,0.9,,1\n300,10,1,1,1.5,-3,0.9,0.5,"
         "1\n400,10,1,1,1.5,-3,0.9,0.7,1\n";
  const RunScore with_column = ScoreRun(ReadRunResult(dir.string()));
  EXPECT_DOUBLE_EQ(with_column.r_to_success, 0.6);
  EXPECT_DOUBLE_EQ(with_column.reachability, 0.9);
  // Fewer than three evaluations: those there are.
  const RunResult short_run = ReadRunResult(Run("b", "PointMaze", "brhpo", 2, {{100, 1, 1}}));
  EXPECT_DOUBLE_EQ(ScoreRun(short_run).final_success, 1.0);
  EXPECT_FALSE(short_run.finished());
}

TEST_F(ReportTest, GroupsByConfigMinusSeedAndComputesTheFigures) {
  // PointMaze brhpo: three seeds scoring 1, 0 and 0.5 (one evaluation each at the budget).
  Run("pm-b-1", "PointMaze", "brhpo", 1, {{300, 1, 1}});
  Run("pm-b-2", "PointMaze", "brhpo", 2, {{300, 0, 1}});
  Run("pm-b-3", "PointMaze", "brhpo", 3, {{300, 0.5, 0}});
  // The same world with k = 20: a group of its own, labelled by the setting.
  Run("pm-b20-1", "PointMaze", "brhpo", 1, {{300, 0.2, 0.2}}, 300, "k = 20\n");
  // flat SAC on PointMaze, two seeds, both 0; and one world where only brhpo ran.
  Run("pm-s-1", "worlds/PointMaze.yaml", "sac", 1, {{300, 0, 0}});
  Run("pm-s-2", "PointMaze", "sac", 2, {{300, 0, 0}});
  Run("r3-b-1", "Reacher3D", "brhpo", 1, {{150, 0.4, 0.4}});
  Run("r3-s-1", "Reacher3D", "sac", 1, {{300, 0.2, 0.2}});
  std::vector<RunResult> runs;
  for (const std::string& d : FindRunDirs({root_})) runs.push_back(ReadRunResult(d));
  ASSERT_EQ(runs.size(), 8u);
  const Report report = BuildReport(runs);
  ASSERT_EQ(report.groups.size(), 5u);
  // FindRunDirs sorts by name: pm-b-1, pm-b-2, pm-b-3, pm-b20-1, pm-s-1, pm-s-2, r3-b-1, r3-s-1.
  const GroupSummary& g = report.groups[0];
  EXPECT_EQ(g.label, "PointMaze brhpo k=10");
  EXPECT_EQ(g.runs.size(), 3u);
  EXPECT_EQ(g.finished, 3);
  EXPECT_DOUBLE_EQ(g.mean, 0.5);
  EXPECT_DOUBLE_EQ(g.se, 0.5 / std::sqrt(3.0));  // std 0.5, n 3
  EXPECT_DOUBLE_EQ(g.median, 0.5);
  EXPECT_DOUBLE_EQ(g.iqm.point, 0.5);  // n = 3: nothing trimmed
  EXPECT_LE(g.iqm.lo, 0.5);
  EXPECT_GE(g.iqm.hi, 0.5);
  EXPECT_DOUBLE_EQ(g.any_mean, 2.0 / 3);
  EXPECT_EQ(report.groups[1].label, "PointMaze brhpo k=20");
  EXPECT_EQ(report.groups[2].label, "PointMaze sac");  // the world file's stem
  EXPECT_EQ(report.groups[2].runs.size(), 2u);
  EXPECT_TRUE(std::isnan(report.groups[2].reach_mean));
  // A variant names only the settings that tell it from its world's other groups of the same
  // algorithm: on Reacher3D there is one brhpo group.
  EXPECT_EQ(report.groups[3].label, "Reacher3D brhpo");
  EXPECT_EQ(report.groups[3].finished, 0);
  EXPECT_EQ(report.groups[3].min_step, 150);
  // P(brhpo k=10 > sac) on PointMaze: x {1, 0, 0.5} against y {0, 0}: (2 + 1 + 2) / 6.
  const auto c =
      std::find_if(report.comparisons.begin(), report.comparisons.end(),
                   [](const Comparison& c) { return c.x == "brhpo k=10" && c.y == "sac"; });
  ASSERT_NE(c, report.comparisons.end());
  EXPECT_EQ(c->worlds, std::vector<std::string>{"PointMaze"});
  EXPECT_DOUBLE_EQ(c->probability.point, 5.0 / 6.0);
  // brhpo against sac on Reacher3D alone: 0.4 > 0.2.
  const auto r3 = std::find_if(report.comparisons.begin(), report.comparisons.end(),
                               [](const Comparison& c) { return c.x == "sac" && c.y == "brhpo"; });
  ASSERT_NE(r3, report.comparisons.end());
  EXPECT_EQ(r3->worlds, std::vector<std::string>{"Reacher3D"});
  EXPECT_DOUBLE_EQ(r3->probability.point, 0.0);
  // sac ran on two worlds: an aggregate over them, the IQM of {0, 0, 0.2} (n = 3: the mean).
  ASSERT_EQ(report.aggregates.size(), 1u);
  EXPECT_EQ(report.aggregates[0].variant, "sac");
  EXPECT_EQ(report.aggregates[0].runs, 3);
  EXPECT_DOUBLE_EQ(report.aggregates[0].iqm.point, 0.2 / 3);
  // The curve: one point per shared evaluation step.
  EXPECT_EQ(g.curve.step, std::vector<double>{300});

  const std::string md = FormatMarkdown(report);
  EXPECT_THAT(md,
              HasSubstr("| PointMaze | brhpo k=10 | 3 | 3 | 300 | 0.50 +- 0.29 | 0.50 | 0.50 ["));
  EXPECT_THAT(md, HasSubstr("| brhpo k=10 | sac | PointMaze | 0.83 ["));
  EXPECT_THAT(md, HasSubstr("| r3-b-1 | Reacher3D | brhpo | 1 | 150 of 300 | 0.40 | 0.40 | - |"));
  // Reproducible: the same seed gives the same text.
  EXPECT_EQ(md, FormatMarkdown(BuildReport(runs)));
  ReportOptions other;
  other.seed = 99;
  EXPECT_NE(md, FormatMarkdown(BuildReport(runs, other)));
}

// GroupBySettings on plain data, as `brhpo plot` hands it over: seeds together, the settings
// that tell groups of one world and algorithm apart in their labels, files on their own.
TEST(GroupBySettings, SeedsOfOneConfigTogetherOtherConfigsNamed) {
  using Settings = std::vector<std::pair<std::string, std::string>>;
  auto run = [](const std::string& k, const std::string& seed, const std::string& steps) {
    return SettingsRun{"PointMaze", "brhpo",
                       Settings{{"world", "PointMaze"},
                                {"algo", "brhpo"},
                                {"seed", seed},
                                {"steps", steps},
                                {"k", k},
                                {"lambda1", "1"}}};
  };
  std::vector<SettingsRun> runs = {
      run("20", "1", "1000"),
      run("20", "2", "20000"),
      run("10", "1", "1000"),
      SettingsRun{"runs/a/eval.csv", "", {}},
      SettingsRun{"AntMaze", "sac",
                  Settings{{"world", "AntMaze"}, {"algo", "sac"}, {"k", "20"}, {"lambda1", "1"}}},
      SettingsRun{"runs/a/eval.csv", "", {}}};
  const std::vector<SettingsGroup> groups = GroupBySettings(runs);
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_EQ(groups[0].runs, (std::vector<size_t>{0, 1}));  // seed and steps are seed-like
  EXPECT_EQ(groups[0].variant, "brhpo k=20");              // lambda1 is the same everywhere
  EXPECT_EQ(groups[0].label, "PointMaze brhpo k=20");
  EXPECT_EQ(PlotLabel(groups[0]), "PointMaze brhpo k=20 (2 seeds)");
  EXPECT_EQ(groups[1].runs, (std::vector<size_t>{2}));
  EXPECT_EQ(PlotLabel(groups[1]), "PointMaze brhpo k=10");
  EXPECT_EQ(groups[2].runs, (std::vector<size_t>{3, 5}));  // the same file twice
  EXPECT_EQ(groups[2].variant, "");
  EXPECT_EQ(PlotLabel(groups[2]), "runs/a/eval.csv (2 seeds)");
  // Alone in its world and algorithm: nothing to tell it from, whatever its settings.
  EXPECT_EQ(groups[3].label, "AntMaze sac");
  // A setting one group lacks differs from one that has it.
  runs = {run("20", "1", "1000"), run("20", "2", "1000")};
  runs[1].settings.pop_back();  // no lambda1
  const std::vector<SettingsGroup> apart = GroupBySettings(runs);
  ASSERT_EQ(apart.size(), 2u);
  EXPECT_EQ(apart[0].label, "PointMaze brhpo lambda1=1");
  EXPECT_EQ(apart[1].label, "PointMaze brhpo");
}

TEST_F(ReportTest, BadRunDirectoriesAreNamed) {
  const std::string dir = Run("x", "PointMaze", "brhpo", 1, {{100, 1, 1}});
  std::ofstream(dir + "/config.txt") << "world = PointMaze\nalgo brhpo\n";
  try {
    ReadRunResult(dir);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + "/config.txt:2:1: error: expected 'key = value', got 'algo brhpo'");
  }
  std::ofstream(dir + "/config.txt") << "world = PointMaze\nalgo = brhpo\nsteps = 10\n";
  EXPECT_THROW(ReadRunResult(dir), Error);  // no seed
  EXPECT_THROW(FindRunDirs({root_ + "/nothing"}), Error);
  fs::create_directories(root_ + "/empty");
  EXPECT_THROW(FindRunDirs({root_ + "/empty"}), Error);
  const std::string no_eval = Run("y", "PointMaze", "brhpo", 1, {});
  EXPECT_THROW(BuildReport({ReadRunResult(no_eval)}), Error);  // no evaluation yet
}

TEST_F(ReportTest, RunStateFromTheDirectory) {
  const std::string dir = Run("st", "PointMaze", "brhpo", 1, {{100, 0, 0}, {200, 0, 0}});
  EXPECT_EQ(ProbeRun(root_ + "/none", 300).state, RunState::kPending);
  EXPECT_EQ(ProbeRun(dir, 300).state, RunState::kBroken);  // no checkpoint
  EXPECT_EQ(ProbeRun(dir, 300).eval_step, 200);
  fs::create_directories(dir + "/checkpoints");
  std::ofstream(dir + "/checkpoints/latest.ckpt") << "x";
  EXPECT_EQ(ProbeRun(dir, 300).state, RunState::kInterrupted);
  EXPECT_EQ(ProbeRun(dir, 200).state, RunState::kDone);
  std::ofstream(root_ + "/st.exit") << "134\n";
  EXPECT_EQ(ProbeRun(dir, 300, root_ + "/st.exit").state, RunState::kFailed);
  EXPECT_EQ(ProbeRun(dir, 300, root_ + "/st.exit").exit_code, 134);
  // Held lock: running; the probe does not keep it (the holder's lock is still exclusive).
  const int fd = ::open((dir + "/.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  EXPECT_FALSE(IsLocked(dir));
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_TRUE(IsLocked(dir));
  EXPECT_EQ(ProbeRun(dir, 200).state, RunState::kRunning);
  ::close(fd);
  EXPECT_FALSE(IsLocked(dir));
  const int again = ::open((dir + "/.lock").c_str(), O_RDWR);
  EXPECT_EQ(::flock(again, LOCK_EX | LOCK_NB), 0);  // nothing left held by the probes
  ::close(again);
  // A half-written last line is not read.
  std::ofstream(dir + "/train.csv") << "step,x\n500,1\n1000,";
  EXPECT_EQ(LastStepOf(dir + "/train.csv"), 500);
  std::ofstream(dir + "/train.csv") << "step,x\n";
  EXPECT_EQ(LastStepOf(dir + "/train.csv"), 0);
}

}  // namespace
}  // namespace brhpo::experiments
