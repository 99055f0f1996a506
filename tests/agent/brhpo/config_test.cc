// BrhpoConfig: per-task defaults, the key table, refusal of bad keys and values, round trip.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo_config.h"
#include "common/error.h"

namespace brhpo {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BrhpoConfig, PaperTableDefaults) {
  BrhpoConfig maze = DefaultConfigFor("AntMaze");
  EXPECT_EQ(maze.k, 20);
  EXPECT_EQ(maze.lambda1, 2.0f);
  EXPECT_EQ(maze.lambda2, 10.0f);
  EXPECT_EQ(maze.start_steps, 5000);
  EXPECT_EQ(maze.HighUpdateEvery(), 20);
  ApplyPreset(&maze, "paper");
  EXPECT_FALSE(maze.high_auto_entropy);
  BrhpoConfig push = DefaultConfigFor("worlds/AntPush.yaml");
  EXPECT_EQ(push.lambda1, 0.5f);
  ApplyPreset(&push, "paper");
  EXPECT_TRUE(push.high_auto_entropy);
  const BrhpoConfig reacher = DefaultConfigFor("Reacher3D");
  EXPECT_EQ(reacher.k, 10);
  EXPECT_EQ(reacher.lambda2, 5.0f);
  EXPECT_EQ(reacher.eval_every, 4000);
}

// A world file of one's own (any name that is not a shipped world's) starts from AntMaze's
// defaults, the ant worlds' normalized observations included; a shipped world's file keeps its
// own whatever its folder. The shipped names are the files in worlds/.
TEST(BrhpoConfig, AWorldOfOnesOwnTakesAntMazesDefaults) {
  const BrhpoConfig mine = DefaultConfigFor("my_worlds/AntPushFree.yaml");
  EXPECT_FALSE(HasOwnDefaults("my_worlds/AntPushFree.yaml"));
  EXPECT_EQ(mine.world, "my_worlds/AntPushFree.yaml");
  BrhpoConfig as_antmaze = DefaultConfigFor("AntMaze");
  as_antmaze.world = mine.world;
  EXPECT_EQ(ConfigToText(mine), ConfigToText(as_antmaze));
  EXPECT_TRUE(mine.normalize_obs);
  EXPECT_TRUE(HasOwnDefaults("elsewhere/AntPush.yaml"));
  EXPECT_EQ(DefaultConfigFor("elsewhere/AntPush.yaml").lambda1, 0.5f);
  EXPECT_TRUE(HasOwnDefaults("HumanoidMaze"));  // its own, not AntMaze's
  // The paper preset on a world of one's own: AntMaze's column (no automatic high entropy).
  BrhpoConfig paper = mine;
  ApplyPreset(&paper, "paper");
  EXPECT_FALSE(paper.high_auto_entropy);

  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(BRHPO_SOURCE_DIR "/worlds")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().stem().string());
  }
  std::vector<std::string> names = ShippedWorldNames();
  std::sort(files.begin(), files.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, files);
}

// The project's defaults for the scales the paper leaves open, and the paper preset that puts
// the literal constants back.
TEST(BrhpoConfig, PresetPaperRestoresTheLiteralConstants) {
  BrhpoConfig c = DefaultConfigFor("PointMaze");
  EXPECT_TRUE(c.high_normalized);
  EXPECT_TRUE(c.clip_subgoals);
  EXPECT_TRUE(c.high_auto_entropy);
  EXPECT_EQ(c.subgoal_range, 3.0f);
  EXPECT_EQ(c.k, 10);
  EXPECT_EQ(c.bonus_r_max, 2.0f);
  EXPECT_FALSE(c.failure_terminal);
  EXPECT_GT(c.high_relabel, 0);
  EXPECT_FALSE(c.observe_achieved);
  EXPECT_TRUE(DefaultConfigFor("Reacher3D").observe_achieved);
  EXPECT_EQ(c.low_alpha, 0.2f);
  EXPECT_EQ(DefaultConfigFor("Reacher3D").low_alpha, 0.02f);
  EXPECT_EQ(DefaultConfigFor("Pusher").low_alpha, 0.02f);
  EXPECT_FALSE(c.normalize_obs);
  EXPECT_TRUE(DefaultConfigFor("Reacher3D").normalize_obs);
  EXPECT_TRUE(DefaultConfigFor("Pusher").normalize_obs);
  for (const char* ant :
       {"AntMazeSmall", "AntMaze", "AntBigMaze", "AntPush", "AntFall", "HumanoidMaze"}) {
    EXPECT_TRUE(DefaultConfigFor(ant).normalize_obs) << ant;
    BrhpoConfig paper = DefaultConfigFor(ant);
    ApplyPreset(&paper, "paper");
    EXPECT_FALSE(paper.normalize_obs) << ant;
  }
  // Only the humanoid is paid for staying up and reset when down; the paper preset takes both
  // away.
  for (const std::string& name : ShippedWorldNames()) {
    const BrhpoConfig world = DefaultConfigFor(name);
    EXPECT_EQ(world.upright_bonus, name == "HumanoidMaze" ? 30.0f : 0.0f) << name;
    EXPECT_EQ(world.fall_terminal, name == "HumanoidMaze") << name;
    BrhpoConfig paper = world;
    ApplyPreset(&paper, "paper");
    EXPECT_EQ(paper.upright_bonus, 0.0f) << name;
    EXPECT_FALSE(paper.fall_terminal) << name;
  }
  EXPECT_EQ(DefaultConfigFor("Reacher3D").high_target_entropy, 0.0f);
  EXPECT_EQ(DefaultConfigFor("Pusher").high_target_entropy, -1.0f);  // unused: fixed alpha
  for (const char* name : {"Reacher3D", "Pusher"}) {                 // the arm keys
    SCOPED_TRACE(name);
    const BrhpoConfig arm = DefaultConfigFor(name);
    EXPECT_EQ(arm.low_relabel, 4);
    EXPECT_TRUE(arm.clip_reach);
    EXPECT_EQ(arm.subgoal_range, 0.4f);
    EXPECT_EQ(arm.reach_floor, 0.1f);
    EXPECT_FALSE(arm.high_auto_entropy);
    EXPECT_EQ(arm.high_alpha, 0.3f);
    EXPECT_EQ(arm.high_gamma, 0.9f);
    BrhpoConfig paper = arm;
    ApplyPreset(&paper, "paper");
    EXPECT_EQ(paper.low_relabel, 0);
    EXPECT_FALSE(paper.clip_reach);
    EXPECT_EQ(paper.reach_floor, 0.0f);
    EXPECT_EQ(paper.high_gamma, 0.0f);
  }
  EXPECT_EQ(DefaultConfigFor("Pusher").high_relabel, 0);  // psi is the tip, the task the puck
  // AntFall's high level looks one episode ahead; the other mazes keep gamma; the paper's
  // preset puts it back.
  BrhpoConfig fall = DefaultConfigFor("AntFall");
  EXPECT_EQ(fall.high_gamma, 0.96f);
  for (const char* maze : {"AntMaze", "AntMazeSmall", "AntPush", "AntBigMaze", "PointMaze"}) {
    EXPECT_EQ(DefaultConfigFor(maze).high_gamma, 0.0f) << maze;
  }
  ApplyPreset(&fall, "paper");
  EXPECT_EQ(fall.high_gamma, 0.0f);
  // AntMazeSmall's low level is egocentric (relative subgoals, no position); the other worlds'
  // is not; the paper's preset puts it back.
  BrhpoConfig small = DefaultConfigFor("AntMazeSmall");
  EXPECT_TRUE(small.low_goal_relative);
  EXPECT_TRUE(small.low_egocentric);
  for (const char* world : {"AntMaze", "AntPush", "AntFall", "PointMaze", "Reacher3D"}) {
    EXPECT_FALSE(DefaultConfigFor(world).low_egocentric) << world;
    EXPECT_FALSE(DefaultConfigFor(world).low_goal_relative) << world;
  }
  ApplyPreset(&small, "paper");
  EXPECT_FALSE(small.low_goal_relative);
  EXPECT_FALSE(small.low_egocentric);
  EXPECT_EQ(c.reach_floor, 0.0f);
  EXPECT_EQ(c.high_alpha, 0.2f);
  EXPECT_EQ(c.high_gamma, 0.0f);
  EXPECT_EQ(c.low_relabel, 0);
  EXPECT_FALSE(c.clip_reach);
  ApplyPreset(&c, "paper");
  EXPECT_FALSE(c.high_normalized);
  EXPECT_FALSE(c.clip_subgoals);
  EXPECT_FALSE(c.high_auto_entropy);
  EXPECT_EQ(c.subgoal_range, 0.0f);
  EXPECT_EQ(c.k, 20);
  EXPECT_EQ(c.bonus_r_max, 0.0f);
  EXPECT_TRUE(c.failure_terminal);
  EXPECT_EQ(c.high_relabel, 0);
  BrhpoConfig arm = DefaultConfigFor("Reacher3D");
  ApplyPreset(&arm, "paper");
  EXPECT_FALSE(arm.observe_achieved);
  EXPECT_FALSE(arm.normalize_obs);
  EXPECT_EQ(arm.low_alpha, 0.2f);
  EXPECT_EQ(arm.low_relabel, 0);
  EXPECT_FALSE(arm.clip_reach);
  EXPECT_EQ(arm.high_target_entropy, -1.0f);
  EXPECT_EQ(arm.reach_floor, 0.0f);
  EXPECT_FALSE(arm.high_auto_entropy);
  EXPECT_EQ(arm.high_alpha, 0.2f);
  EXPECT_EQ(arm.high_gamma, 0.0f);
  // reach_floor is a key (0 = the paper's R) and takes no negative value.
  BrhpoConfig f = DefaultConfigFor("Reacher3D");
  SetConfigValue(&f, "reach_floor", "0.1", Location{"x.txt", 3, 0, ""});
  EXPECT_FLOAT_EQ(f.reach_floor, 0.1f);
  EXPECT_EQ(GetConfigValue(f, "reach_floor"), "0.1");
  ApplyPreset(&f, "paper");
  EXPECT_EQ(f.reach_floor, 0.0f);
  EXPECT_THAT(ErrorOf([&] {
                SetConfigValue(&f, "reach_floor", "-1", Location{"x.txt", 3, 0, ""});
              }),
              ::testing::HasSubstr("reach_floor"));
  BrhpoConfig d = DefaultConfigFor("PointMaze");
  ApplyPreset(&d, "default");
  EXPECT_EQ(ConfigToText(d), ConfigToText(DefaultConfigFor("PointMaze")));
  EXPECT_THAT(ErrorOf([&] { ApplyPreset(&d, "papr"); }),
              ::testing::HasSubstr("did you mean 'paper'"));
}

TEST(BrhpoConfig, VariantsSwitchTheWeights) {
  BrhpoConfig c;
  c.lambda1 = 2;
  c.lambda2 = 10;
  struct Case {
    Algo algo;
    float l1, l2;
  };
  for (const Case& t :
       {Case{Algo::kBrhpo, 2, 10}, Case{Algo::kVanilla, 0, 0}, Case{Algo::kNoReg, 0, 10},
        Case{Algo::kNoBonus, 2, 0}, Case{Algo::kSac, 0, 0}, Case{Algo::kReleased, 0, 10}}) {
    c.algo = t.algo;
    EXPECT_EQ(c.EffectiveLambda1(), t.l1) << AlgoName(t.algo);
    EXPECT_EQ(c.EffectiveLambda2(), t.l2) << AlgoName(t.algo);
    EXPECT_EQ(ParseAlgo(AlgoName(t.algo)), t.algo);
  }
}

TEST(BrhpoConfig, SetAndGet) {
  BrhpoConfig c;
  ApplyConfigAssignment(&c, "k=7");
  ApplyConfigAssignment(&c, "lambda1 = 0.25");
  ApplyConfigAssignment(&c, "steps=3e6");
  ApplyConfigAssignment(&c, "distance=linf");
  ApplyConfigAssignment(&c, "high_auto_entropy=true");
  ApplyConfigAssignment(&c, "algo=noreg");
  EXPECT_EQ(c.k, 7);
  EXPECT_EQ(c.lambda1, 0.25f);
  EXPECT_EQ(c.steps, 3000000);
  EXPECT_EQ(c.distance, DistanceKind::kLinf);
  EXPECT_TRUE(c.high_auto_entropy);
  EXPECT_EQ(c.algo, Algo::kNoReg);
  EXPECT_EQ(GetConfigValue(c, "lambda1"), "0.25");
}

// noise_sigma: "world" (the world file's own, the default) or a number >= 0, which the
// training and evaluation environments take (app/cmd_train.cc, NoiseOptions).
TEST(BrhpoConfig, NoiseSigmaIsTheWorldsUnlessSet) {
  BrhpoConfig c = DefaultConfigFor("AntMazeSmall");
  EXPECT_LT(c.noise_sigma, 0.0f);
  EXPECT_EQ(GetConfigValue(c, "noise_sigma"), "world");
  ApplyConfigAssignment(&c, "noise_sigma=0.05");
  EXPECT_EQ(c.noise_sigma, 0.05f);
  EXPECT_EQ(GetConfigValue(c, "noise_sigma"), "0.05");
  BrhpoConfig back;
  ApplyConfigText(&back, ConfigToText(c), "config.txt");
  EXPECT_EQ(back.noise_sigma, 0.05f);
  ApplyConfigAssignment(&c, "noise_sigma=0");
  EXPECT_EQ(c.noise_sigma, 0.0f);
  ApplyConfigAssignment(&c, "noise_sigma=world");
  EXPECT_LT(c.noise_sigma, 0.0f);
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "noise_sigma=-0.1"); }),
              HasSubstr("noise_sigma: must be >= 0, got -0.1 (or 'world'"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "noise_sigma=wrld"); }),
              HasSubstr("noise_sigma: 'wrld' is not a number (or 'world'"));
  // The paper preset keeps it: it is the task's, not one of the paper's constants.
  ApplyConfigAssignment(&c, "noise_sigma=0.1");
  ApplyPreset(&c, "paper");
  EXPECT_EQ(c.noise_sigma, 0.1f);
}

TEST(BrhpoConfig, RefusesBadKeysAndValuesNamingTheKey) {
  BrhpoConfig c;
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "lamda1=2"); }),
              HasSubstr("lamda1: unknown config key (did you mean 'lambda1'?)"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "k=ten"); }),
              HasSubstr("k: 'ten' is not an integer"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "k=0"); }), HasSubstr("k: must be >= 1"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "lambda2=-1"); }),
              HasSubstr("lambda2: must be >= 0"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "algo=hiro"); }),
              HasSubstr("algo: unknown algorithm 'hiro'"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "k"); }), HasSubstr("expected key=value"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigAssignment(&c, "gamma=0.9x"); }),
              HasSubstr("gamma: '0.9x' is not a number"));
  // Nothing was changed by the refused assignments.
  EXPECT_EQ(c.k, BrhpoConfig{}.k);
}

TEST(BrhpoConfig, FileErrorsNameFileAndLine) {
  BrhpoConfig c;
  EXPECT_EQ(ErrorOf([&] { ApplyConfigText(&c, "# comment\nk = 5\n\nbatch = 3\n", "my.cfg"); }),
            "my.cfg:4: error: batch: unknown config key (did you mean 'batch_size'?)");
  EXPECT_EQ(c.k, 5);
  EXPECT_THAT(ErrorOf([&] { ApplyConfigText(&c, "k 5\n", "my.cfg"); }),
              HasSubstr("my.cfg:1: error: expected 'key = value'"));
}

TEST(BrhpoConfig, TextRoundTrip) {
  BrhpoConfig a = DefaultConfigFor("AntFall");
  a.seed = 42;
  a.lambda1 = 0.123456789f;
  a.distance = DistanceKind::kL1;
  a.algo = Algo::kReleased;
  BrhpoConfig b;
  ApplyConfigText(&b, ConfigToText(a), "config.txt");
  EXPECT_EQ(ConfigToText(a), ConfigToText(b));
  EXPECT_EQ(b.lambda1, a.lambda1);
  EXPECT_EQ(b.seed, 42u);
  EXPECT_EQ(b.world, "AntFall");
}

// ResolveConfig's precedence: world defaults < the world's agent block < preset < config file
// < --algo/--steps/--seed < --set; the world block's errors name the world and the key.
TEST(ResolveConfig, EachSourceOverridesTheOnesBeforeIt) {
  std::vector<std::string> asked;
  const WorldAgentBlock block = [&](const std::string& world) {
    asked.push_back(world);
    return std::vector<std::pair<std::string, std::string>>{
        {"k", "15"}, {"lambda1", "3"}, {"start_steps", "700"}, {"eval_every", "900"}};
  };
  const std::string file = ::testing::TempDir() + "resolve_config_test.txt";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("lambda1 = 4\nstart_steps = 800\nseed = 9\n", f);
    std::fclose(f);
  }
  ConfigSources s;
  s.world = "PointMaze";
  s.config_file = file;
  s.algo = "noreg";
  s.seed = 5;
  s.sets = {"start_steps=1000"};
  const BrhpoConfig c = ResolveConfig(s, block);
  EXPECT_EQ(asked, std::vector<std::string>{"PointMaze"});
  EXPECT_EQ(c.world, "PointMaze");
  EXPECT_EQ(c.k, 15);              // the block over the world's defaults
  EXPECT_EQ(c.eval_every, 900);    // the block alone
  EXPECT_EQ(c.lambda1, 4.0f);      // the file over the block
  EXPECT_EQ(c.seed, 5u);           // --seed over the file
  EXPECT_EQ(c.start_steps, 1000);  // --set over all
  EXPECT_EQ(c.algo, Algo::kNoReg);
  EXPECT_EQ(c.steps, DefaultConfigFor("PointMaze").steps);

  // No world named: the config file's, else AntMaze.
  ConfigSources none;
  EXPECT_EQ(ResolveConfig(none, nullptr).world, "AntMaze");

  const WorldAgentBlock bad = [](const std::string&) {
    return std::vector<std::pair<std::string, std::string>>{{"k", "0"}};
  };
  try {
    ResolveConfig(s, bad);
    FAIL() << "k = 0 accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("PointMaze"));
    EXPECT_THAT(e.what(), HasSubstr("PointMaze (its agent: block): error: k: must be >= 1"));
  }
}

// value_cap is on by default on every world and for every algorithm but the released formulas
// (their coded bonus is positive and unbounded: there is no bound to cap at), whichever source
// names the algorithm; the paper preset takes it off; a source that asks for it with the
// released formulas is refused, naming the key.
TEST(ResolveConfig, ValueCapIsOnByDefaultButNotForTheReleasedFormulas) {
  for (const std::string& name : ShippedWorldNames()) {
    EXPECT_TRUE(DefaultConfigFor(name).value_cap) << name;
    BrhpoConfig paper = DefaultConfigFor(name);
    ApplyPreset(&paper, "paper");
    EXPECT_FALSE(paper.value_cap) << name;
  }
  for (const char* algo : {"brhpo", "noreg", "nobonus", "vanilla", "sac"}) {
    ConfigSources s;
    s.world = "AntMazeSmall";
    s.algo = algo;
    EXPECT_TRUE(ResolveConfig(s, nullptr).value_cap) << algo;
  }
  ConfigSources released;
  released.world = "AntMazeSmall";
  released.algo = "released";
  EXPECT_FALSE(ResolveConfig(released, nullptr).value_cap);

  // The algorithm from a config file, and from the world's agent block.
  const std::string file = ::testing::TempDir() + "resolve_value_cap_test.txt";
  auto write = [&](const char* text) {
    std::FILE* f = std::fopen(file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text, f);
    std::fclose(f);
  };
  write("algo = released\n");
  ConfigSources from_file;
  from_file.world = "AntMazeSmall";
  from_file.config_file = file;
  EXPECT_FALSE(ResolveConfig(from_file, nullptr).value_cap);
  const WorldAgentBlock block = [](const std::string&) {
    return std::vector<std::pair<std::string, std::string>>{{"algo", "released"}};
  };
  ConfigSources from_block;
  from_block.world = "AntMazeSmall";
  EXPECT_FALSE(ResolveConfig(from_block, block).value_cap);
  // --algo sac after a file that says released: the cap is back on.
  from_file.algo = "sac";
  EXPECT_TRUE(ResolveConfig(from_file, nullptr).value_cap);

  // Asked for explicitly, by --set or by the file, with the released formulas: refused.
  const std::string refused =
      "error: value_cap: cannot be used with algo=released (its coded low reward is positive; "
      "set value_cap=false)";
  ConfigSources set = released;
  set.sets = {"value_cap=true"};
  write("algo = released\nvalue_cap = true\n");
  ConfigSources file_on;
  file_on.world = "AntMazeSmall";
  file_on.config_file = file;
  for (const ConfigSources& bad : {set, file_on}) {
    try {
      ResolveConfig(bad, nullptr);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), refused);
    }
  }
  // gamma = 1 has no bound either: the message says how to go on.
  ConfigSources undiscounted;
  undiscounted.world = "AntMazeSmall";
  undiscounted.sets = {"gamma=1"};
  try {
    ResolveConfig(undiscounted, nullptr);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "error: value_cap: needs gamma < 1 (set value_cap=false to bootstrap uncapped)");
  }
  undiscounted.sets.push_back("value_cap=false");
  EXPECT_FALSE(ResolveConfig(undiscounted, nullptr).value_cap);
}

}  // namespace
}  // namespace brhpo
