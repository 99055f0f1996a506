// Trainer: update counts per level, same seed -> same run, resume == uninterrupted, and a
// complete run directory (smoke).
#include "agent/brhpo/trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "agent/brhpo/run_directory.h"
#include "agent/sac/detail_sac.h"
#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/trajectory.h"
#include "tests/agent/brhpo/point_env.h"
#include "tests/support/temp_path.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;
using testing::PointEnv;
using testing::UniqueTempPath;

// The paper preset: the schedule counts below are those of the paper's formulas (with
// hindsight copies D_h would hold a batch sooner).
BrhpoConfig TinyConfig(Algo algo, const std::string& preset = "paper") {
  BrhpoConfig c;
  c.world = "PointTest";
  ApplyPreset(&c, preset);
  c.algo = algo;
  if (algo == Algo::kReleased) c.value_cap = false;  // as ResolveConfig resolves it
  c.seed = 5;
  c.k = 5;
  c.batch_size = 16;
  c.low_replay = 5000;
  c.high_replay = 1000;
  c.hidden_width = 16;
  c.threads = 1;
  c.steps = 200;
  c.start_steps = 60;
  c.eval_every = 100;
  c.eval_episodes = 2;
  c.record_episodes = 1;
  c.checkpoint_every = 100;
  return c;
}

struct Recorded {
  std::vector<EpisodeMetrics> episodes;
  std::vector<EvalResult> evals;
};

void RunToEnd(Trainer* t, Recorded* run) {
  while (t->Step()) {
    if (t->episode_finished()) run->episodes.push_back(t->last_episode());
    if (t->eval_finished()) run->evals.push_back(t->last_eval());
  }
}

void ExpectSameEpisode(const EpisodeMetrics& a, const EpisodeMetrics& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.episode, b.episode);
  EXPECT_EQ(a.episode_return, b.episode_return);
  EXPECT_EQ(a.final_distance, b.final_distance);
  EXPECT_EQ(a.updates.low_updates, b.updates.low_updates);
  EXPECT_EQ(a.updates.high_updates, b.updates.high_updates);
  EXPECT_EQ(a.updates.low_critic_loss, b.updates.low_critic_loss);
  EXPECT_EQ(a.updates.high_actor_loss, b.updates.high_actor_loss);
  EXPECT_EQ(a.updates.high_reg_term, b.updates.high_reg_term);
  EXPECT_EQ(a.updates.high_entropy, b.updates.high_entropy);
  EXPECT_EQ(a.updates.low_mean_q, b.updates.low_mean_q);
}

void ExpectSameEval(const EvalResult& a, const EvalResult& b) {
  EXPECT_EQ(a.train_step, b.train_step);
  EXPECT_EQ(a.metrics.success, b.metrics.success);
  EXPECT_EQ(a.metrics.final_distance, b.metrics.final_distance);
  EXPECT_EQ(a.metrics.episode_return, b.metrics.episode_return);
  EXPECT_TRUE(a.metrics.reachability == b.metrics.reachability ||
              (std::isnan(a.metrics.reachability) && std::isnan(b.metrics.reachability)));
}

TEST(Trainer, UpdateCountsPerLevel) {
  // k = 5, batch 16, 200 steps in 50-step episodes. D_l fills in blocks of 5 after each
  // subtask: it first holds 16 after step 20, so low updates at steps 20..200 = 181.
  // D_h first holds 16 transitions after step 80; high updates at 80, 85, ..., 200 = 25.
  PointEnv env, eval_env;
  Trainer t(TinyConfig(Algo::kBrhpo), &env, &eval_env);
  Recorded run;
  RunToEnd(&t, &run);
  EXPECT_EQ(t.env_steps(), 200);
  int64_t low = 0, high = 0;
  for (const EpisodeMetrics& e : run.episodes) {
    low += e.updates.low_updates;
    high += e.updates.high_updates;
  }
  EXPECT_EQ(low, 181);
  EXPECT_EQ(high, 25);
  EXPECT_EQ(t.agent().low().update_count(), 181);
  EXPECT_EQ(t.agent().high()->update_count(), 25);
  // Evaluations at the episode ends where a multiple of 100 was crossed (100, 200).
  ASSERT_EQ(run.evals.size(), 2u);
  EXPECT_EQ(run.evals[0].train_step, 100);
  EXPECT_EQ(run.evals[1].train_step, 200);
  EXPECT_EQ(run.evals[1].trajectories.size(), 1u);
  EXPECT_EQ(run.evals[1].trajectories[0].achieved.size(), 51u);
  EXPECT_EQ(run.evals[1].trajectories[0].subtasks.size(), 10u);

  // Flat SAC: one transition per step, updates from step 16 on = 185, no high level.
  PointEnv env2, eval_env2;
  Trainer flat(TinyConfig(Algo::kSac), &env2, &eval_env2);
  Recorded flat_run;
  RunToEnd(&flat, &flat_run);
  EXPECT_EQ(flat.agent().low().update_count(), 185);
  EXPECT_EQ(flat.agent().high(), nullptr);
  EXPECT_TRUE(std::isnan(flat_run.evals.back().metrics.reachability));

  // A slower schedule: high update every 10 steps, low every 2.
  BrhpoConfig c = TinyConfig(Algo::kBrhpo);
  c.high_update_every = 10;
  c.low_update_every = 2;
  PointEnv env3, eval_env3;
  Trainer slow(c, &env3, &eval_env3);
  Recorded slow_run;
  RunToEnd(&slow, &slow_run);
  EXPECT_EQ(slow.agent().low().update_count(), 91);    // even steps 20..200
  EXPECT_EQ(slow.agent().high()->update_count(), 13);  // 80, 90, ..., 200
}

TEST(Trainer, SameSeedSameRunAndOtherSeedOtherRun) {
  Recorded runs[3];
  for (int i = 0; i < 3; ++i) {
    BrhpoConfig c = TinyConfig(Algo::kBrhpo);
    if (i == 2) c.seed = 6;
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    RunToEnd(&t, &runs[i]);
  }
  ASSERT_EQ(runs[0].episodes.size(), runs[1].episodes.size());
  for (size_t i = 0; i < runs[0].episodes.size(); ++i) {
    ExpectSameEpisode(runs[0].episodes[i], runs[1].episodes[i]);
  }
  for (size_t i = 0; i < runs[0].evals.size(); ++i)
    ExpectSameEval(runs[0].evals[i], runs[1].evals[i]);
  EXPECT_NE(runs[0].episodes.back().episode_return, runs[2].episodes.back().episode_return);
}

// A profiled run (`bench train`'s StepProfile) counts every step and update, its parts add up
// to no more than the whole, and profiling changes nothing the run does.
TEST(Trainer, ProfileCountsThePartsAndChangesNothing) {
  Recorded plain, profiled;
  {
    PointEnv env, eval_env;
    Trainer t(TinyConfig(Algo::kBrhpo), &env, &eval_env);
    RunToEnd(&t, &plain);
  }
  PointEnv env, eval_env;
  Trainer t(TinyConfig(Algo::kBrhpo), &env, &eval_env);
  StepProfile profile;
  t.set_profile(&profile);
  RunToEnd(&t, &profiled);
  ASSERT_EQ(plain.episodes.size(), profiled.episodes.size());
  for (size_t i = 0; i < plain.episodes.size(); ++i) {
    ExpectSameEpisode(plain.episodes[i], profiled.episodes[i]);
  }
  EXPECT_EQ(profile.steps, 200);
  EXPECT_EQ(profile.low.count, 181);  // the schedule of UpdateCountsPerLevel
  EXPECT_EQ(profile.high.count, 25);
  const double parts = profile.act + profile.env + profile.observe + profile.low.sample +
                       profile.low.step + profile.high.sample + profile.high.step;
  EXPECT_GT(profile.low.step, 0.0);
  EXPECT_GT(profile.high.step, 0.0);
  EXPECT_GT(profile.env, 0.0);
  EXPECT_LE(parts, profile.total);
  // Turned off, nothing more is counted; ExtraLowUpdate adds one update outside the schedule.
  t.set_profile(nullptr);
  const int64_t before = t.agent().low().update_count();
  Rng rng(3);
  t.agent().ExtraLowUpdate(rng);
  EXPECT_EQ(t.agent().low().update_count(), before + 1);
  EXPECT_EQ(profile.low.count, 181);
}

TEST(Trainer, ResumeEqualsUninterrupted) {
  // The paper preset, the project's defaults (hindsight copies drawn at episode ends, the
  // normalized high level) and flat SAC.
  for (const auto& [algo, preset] : std::vector<std::pair<Algo, std::string>>{
           {Algo::kBrhpo, "paper"}, {Algo::kBrhpo, "default"}, {Algo::kSac, "paper"}}) {
    SCOPED_TRACE(AlgoName(algo) + " " + preset);
    const BrhpoConfig c = TinyConfig(algo, preset);
    Recorded whole;
    {
      PointEnv env, eval_env;
      Trainer t(c, &env, &eval_env);
      RunToEnd(&t, &whole);
    }
    // Interrupted after two episodes, saved to a file, loaded into a fresh trainer.
    const std::string path = UniqueTempPath("resume_" + AlgoName(algo) + "_" + preset) + ".ckpt";
    Recorded first, second;
    {
      PointEnv env, eval_env;
      Trainer t(c, &env, &eval_env);
      while (t.Step()) {
        if (t.episode_finished()) first.episodes.push_back(t.last_episode());
        if (t.eval_finished()) first.evals.push_back(t.last_eval());
        if (t.episode_finished() && t.episodes() == 2) break;
      }
      EXPECT_THROW(
          {
            t.Step();
            Checkpoint mid;
            t.Save(&mid);
          },
          Error);  // mid-episode: refused
      ASSERT_EQ(first.episodes.size(), 2u);
    }
    {
      PointEnv env, eval_env;
      Trainer t(c, &env, &eval_env);
      for (int i = 0; i < 100; ++i) t.Step();  // two full episodes
      ASSERT_TRUE(t.at_episode_boundary());
      Checkpoint ckpt;
      t.Save(&ckpt);
      ckpt.Save(path);
    }
    {
      PointEnv env, eval_env;
      Trainer t(c, &env, &eval_env);
      t.Load(Checkpoint::Load(path));
      EXPECT_EQ(t.env_steps(), 100);
      RunToEnd(&t, &second);
    }
    ASSERT_EQ(first.episodes.size() + second.episodes.size(), whole.episodes.size());
    for (size_t i = 0; i < second.episodes.size(); ++i) {
      ExpectSameEpisode(second.episodes[i], whole.episodes[i + 2]);
    }
    ASSERT_EQ(first.evals.size() + second.evals.size(), whole.evals.size());
    ExpectSameEval(second.evals.back(), whole.evals.back());
  }
}

// `fell` (train.csv per episode, eval.csv as a share): NaN where the env counts no falls, else
// whether the robot was down at some step; `upright`, the share of steps it was up. Below
// y = 0 the point (which starts at the origin) is down for part of some episodes.
TEST(Trainer, FallsAreCountedWhereTheEnvCountsThem) {
  for (const float below : {std::nanf(""), -10.0f, 10.0f, 0.0f}) {
    SCOPED_TRACE("fallen below y = " + std::to_string(below));
    const BrhpoConfig c = TinyConfig(Algo::kBrhpo);
    PointEnv env, eval_env;
    env.set_fall_below(below);
    eval_env.set_fall_below(below);
    Trainer t(c, &env, &eval_env);
    Recorded run;
    RunToEnd(&t, &run);
    ASSERT_FALSE(run.episodes.empty());
    ASSERT_FALSE(run.evals.empty());
    int partly_up = 0;
    for (const EpisodeMetrics& m : run.episodes) {
      if (std::isnan(below)) {
        EXPECT_TRUE(std::isnan(m.fell));
        EXPECT_TRUE(std::isnan(m.upright));
      } else if (below == 0.0f) {
        EXPECT_GE(m.upright, 0.0f);
        EXPECT_LE(m.upright, 1.0f);
        EXPECT_EQ(m.fell, m.upright < 1.0f ? 1.0f : 0.0f);
        // A share of the episode's steps: a whole number of them.
        const float steps_up = m.upright * static_cast<float>(m.length);
        EXPECT_NEAR(steps_up, std::round(steps_up), 1e-3f);
        partly_up += m.upright > 0.0f && m.upright < 1.0f ? 1 : 0;
      } else {
        EXPECT_EQ(m.fell, below > 0 ? 1.0f : 0.0f);  // always down, or never
        EXPECT_EQ(m.upright, below > 0 ? 0.0f : 1.0f);
      }
    }
    if (below == 0.0f) {
      EXPECT_GT(partly_up, 0);
      for (const EvalResult& e : run.evals) {
        EXPECT_GE(e.metrics.upright, 0.0f);
        EXPECT_LE(e.metrics.upright, 1.0f);
        EXPECT_GE(e.metrics.fell, e.metrics.upright < 1.0f ? 0.1f : 0.0f);
      }
      continue;
    }
    for (const EvalResult& e : run.evals) {
      if (std::isnan(below)) {
        EXPECT_TRUE(std::isnan(e.metrics.fell));
        EXPECT_TRUE(std::isnan(e.metrics.upright));
        EXPECT_EQ(FormatEvalLine("eval", e).find("fell"), std::string::npos);
      } else {
        EXPECT_EQ(e.metrics.upright, below > 0 ? 0.0f : 1.0f);
        EXPECT_EQ(e.metrics.fell, below > 0 ? 1.0f : 0.0f);
        EXPECT_NE(FormatEvalLine("eval", e).find(below > 0 ? "  fell 1.00" : "  fell 0.00"),
                  std::string::npos);
      }
    }
  }
}

// fall_terminal: a fall ends the training episode at the step it happens; evaluation episodes
// go on to the time limit.
TEST(Trainer, FallTerminalEndsTrainingEpisodesOnly) {
  for (Algo algo : {Algo::kBrhpo, Algo::kSac}) {
    SCOPED_TRACE(AlgoName(algo));
    BrhpoConfig c = TinyConfig(algo);
    c.upright_bonus = 1.0f;
    c.fall_terminal = true;
    c.steps = 400;
    PointEnv env, eval_env;
    env.set_fall_below(0.0f);
    eval_env.set_fall_below(0.0f);
    Trainer t(c, &env, &eval_env);
    Recorded run;
    RunToEnd(&t, &run);
    int ended_by_falls = 0;
    for (const EpisodeMetrics& m : run.episodes) {
      if (m.fell == 1.0f) {
        ++ended_by_falls;
        EXPECT_NEAR(m.upright, static_cast<float>(m.length - 1) / m.length, 1e-6f);
      } else {
        EXPECT_EQ(m.length, env.max_episode_steps());
      }
    }
    EXPECT_GT(ended_by_falls, 3);
    ASSERT_FALSE(run.evals.empty());
    for (const EvalResult& e : run.evals) {
      ASSERT_FALSE(e.trajectories.empty());
      EXPECT_EQ(static_cast<int>(e.trajectories[0].achieved.size()),
                eval_env.max_episode_steps() + 1);
    }
  }
  BrhpoConfig no_bonus = TinyConfig(Algo::kBrhpo);
  no_bonus.fall_terminal = true;
  try {
    no_bonus.Validate();
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fall_terminal: needs upright_bonus > 0"),
              std::string::npos)
        << e.what();
  }
}

// KeysIgnoredBy: the keys `brhpo report` and `plot` leave out of a run's group. Changing any
// one of them changes nothing the run does (every episode's metrics and losses, every
// evaluation and its recorded subtasks, bit for bit on one machine); changing a key the
// algorithm does read does change the run, so the comparison can fail.
TEST(Trainer, KeysAnAlgorithmIgnoresChangeNothing) {
  // A value other than TinyConfig's for each key some algorithm ignores (booleans: flipped).
  const std::vector<std::pair<std::string, std::string>> other = {
      {"k", "7"},
      {"lambda1", "5"},
      {"lambda2", "3"},
      {"distance", "l1"},
      {"reachability_eps", "0.001"},
      {"subgoal_range", "2"},
      {"high_update_every", "3"},
      {"high_reward_scale", "0.5"},
      {"bonus_r_max", "0.5"},
      {"reach_floor", "0.3"},
      {"high_relabel", "2"},
      {"low_relabel", "3"},
      {"high_replay", "500"},
      {"high_gamma", "0.8"},
      {"high_alpha", "0.05"},
      {"high_target_entropy", "-2"},
      {"low_alpha", "0.05"},
  };
  auto changed = [&](BrhpoConfig c, const std::string& key) {
    const std::string was = GetConfigValue(c, key);
    std::string value;
    if (was == "true" || was == "false") {
      value = was == "true" ? "false" : "true";
    } else {
      for (const auto& kv : other) {
        if (kv.first == key) value = kv.second;
      }
    }
    EXPECT_FALSE(value.empty()) << key << ": give the test another value for it";
    if (!value.empty()) SetConfigValue(&c, key, value);
    EXPECT_NE(GetConfigValue(c, key), was) << key;
    return c;
  };
  auto run = [](const BrhpoConfig& c) {
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    Recorded r;
    RunToEnd(&t, &r);
    return r;
  };
  auto same = [](const Recorded& a, const Recorded& b) {
    if (a.episodes.size() != b.episodes.size() || a.evals.size() != b.evals.size()) return false;
    for (size_t i = 0; i < a.episodes.size(); ++i) {
      const EpisodeMetrics &x = a.episodes[i], &y = b.episodes[i];
      if (x.episode_return != y.episode_return || x.final_distance != y.final_distance ||
          x.updates.low_updates != y.updates.low_updates ||
          x.updates.high_updates != y.updates.high_updates ||
          x.updates.low_critic_loss != y.updates.low_critic_loss ||
          x.updates.low_actor_loss != y.updates.low_actor_loss ||
          x.updates.high_critic_loss != y.updates.high_critic_loss ||
          x.updates.high_actor_loss != y.updates.high_actor_loss) {
        return false;
      }
    }
    for (size_t i = 0; i < a.evals.size(); ++i) {
      const EvalResult &x = a.evals[i], &y = b.evals[i];
      if (x.metrics.episode_return != y.metrics.episode_return ||
          x.metrics.final_distance != y.metrics.final_distance ||
          x.trajectories.size() != y.trajectories.size()) {
        return false;
      }
      for (size_t j = 0; j < x.trajectories.size(); ++j) {
        const Trajectory &p = x.trajectories[j], &q = y.trajectories[j];
        if (p.subtasks.size() != q.subtasks.size() || p.achieved != q.achieved) return false;
        for (size_t m = 0; m < p.subtasks.size(); ++m) {
          if (p.subtasks[m].subgoal != q.subtasks[m].subgoal) return false;
        }
      }
    }
    return true;
  };
  for (const Algo algo :
       {Algo::kSac, Algo::kNoReg, Algo::kNoBonus, Algo::kVanilla, Algo::kReleased}) {
    SCOPED_TRACE(AlgoName(algo));
    const BrhpoConfig base = TinyConfig(algo, "default");
    const Recorded reference = run(base);
    for (const std::string& key : KeysIgnoredBy(algo)) {
      EXPECT_TRUE(same(reference, run(changed(base, key)))) << key << " changed the run";
    }
    // The control: a key every algorithm reads does change the run (BrHPO's own keys below).
    EXPECT_FALSE(same(reference, run(changed(base, "low_alpha")))) << "low_alpha";
  }
  const BrhpoConfig brhpo = TinyConfig(Algo::kBrhpo, "default");
  EXPECT_TRUE(KeysIgnoredBy(Algo::kBrhpo).empty());
  for (const std::string key : {"lambda1", "lambda2", "k", "high_alpha"}) {
    EXPECT_FALSE(same(run(brhpo), run(changed(brhpo, key)))) << key << " left BrHPO unchanged";
  }

  // What the groups are made of: everything but the ignored keys, in file order.
  BrhpoConfig flat = TinyConfig(Algo::kSac, "default");
  const auto read = ConfigValuesRead(flat);
  EXPECT_EQ(read.size(), ConfigKeys().size() - KeysIgnoredBy(Algo::kSac).size());
  for (const auto& kv : read) {
    EXPECT_NE(kv.first, "lambda1");
    EXPECT_NE(kv.first, "high_alpha");
  }
  EXPECT_EQ(ConfigValuesRead(changed(flat, "high_alpha")), read);
  EXPECT_NE(ConfigValuesRead(changed(flat, "low_alpha")), read);
}

TEST(Trainer, LoadRefusesAnotherAlgorithm) {
  PointEnv env, eval_env;
  Trainer t(TinyConfig(Algo::kBrhpo), &env, &eval_env);
  Checkpoint ckpt;
  t.Save(&ckpt);
  PointEnv env2, eval_env2;
  Trainer flat(TinyConfig(Algo::kSac), &env2, &eval_env2);
  EXPECT_THROW(flat.Load(ckpt), Error);
}

std::vector<std::string> CsvRows(const std::string& path, int drop_last_columns) {
  std::istringstream in(ReadWholeFile(path));
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    for (int i = 0; i < drop_last_columns; ++i) line = line.substr(0, line.rfind(','));
    rows.push_back(line);
  }
  return rows;
}

TEST(TrainInRunDirectory, WritesACompleteRunAndResumesExactly) {
  const std::string root = UniqueTempPath("run_test");
  fs::remove_all(root);
  BrhpoConfig c = TinyConfig(Algo::kBrhpo);
  // Uninterrupted.
  {
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    RunDirectory dir = RunDirectory::Create(root + "/whole", c);
    const TrainLoopResult r = TrainInRunDirectory(&t, &dir, {});
    EXPECT_FALSE(r.interrupted);
  }
  for (const char* f : {"config.txt", "train.csv", "eval.csv", "checkpoints/latest.ckpt",
                        "checkpoints/step_000000100.ckpt", "checkpoints/step_000000200.ckpt",
                        "trajectories/step_000000200_ep0.json"}) {
    EXPECT_TRUE(fs::exists(root + "/whole/" + f)) << f;
  }
  const auto eval_rows = CsvRows(root + "/whole/eval.csv", 0);
  ASSERT_EQ(eval_rows.size(), 3u);
  EXPECT_EQ(eval_rows[0], kEvalColumns);
  EXPECT_EQ(CsvRows(root + "/whole/train.csv", 0).size(), 5u);
  const Trajectory traj = ReadTrajectory(root + "/whole/trajectories/step_000000100_ep0.json");
  EXPECT_EQ(traj.algo, "brhpo");
  EXPECT_EQ(traj.subtasks.size(), 10u);
  // latest.ckpt and previous.ckpt (200 and 100) hold the full state, the numbered files the
  // policy: it evaluates, but a trainer refuses to go on from it.
  const Checkpoint latest = Checkpoint::Load(root + "/whole/checkpoints/latest.ckpt");
  const Checkpoint previous = Checkpoint::Load(root + "/whole/checkpoints/previous.ckpt");
  const Checkpoint snapshot = Checkpoint::Load(root + "/whole/checkpoints/step_000000200.ckpt");
  EXPECT_TRUE(latest.Has("replay_low") && latest.Has("replay_high"));
  EXPECT_TRUE(previous.Has("replay_low"));
  EXPECT_EQ(CheckpointEnvSteps(previous), 100);
  EXPECT_FALSE(snapshot.Has("replay_low") || snapshot.Has("replay_high"));
  for (const std::string& name : snapshot.SectionNames()) {  // the same policy and counters
    EXPECT_TRUE(latest.Get(name) == snapshot.Get(name)) << name;
  }
  {
    PointEnv env;
    const TrainedPolicy policy = LoadTrainedPolicy(snapshot, c, EnvSpec::Of(env));
    EXPECT_EQ(policy.env_steps, 200);
    PointEnv train_env, eval_env;
    Trainer t(c, &train_env, &eval_env);
    try {
      t.Load(snapshot);
      ADD_FAILURE() << "a policy snapshot was taken as a resume point";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("holds the policy only"), std::string::npos) << e.what();
    }
  }
  // The resolved config reads back.
  EXPECT_EQ(ConfigToText(RunDirectory::Open(root + "/whole").config()), ConfigToText(c));
  EXPECT_THROW(RunDirectory::Create(root + "/whole", c), Error);

  // Stopped at the first episode end, then resumed from the run directory.
  std::atomic<bool> stop{true};
  {
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    RunDirectory dir = RunDirectory::Create(root + "/split", c);
    TrainLoopOptions o;
    o.stop = &stop;
    const TrainLoopResult r = TrainInRunDirectory(&t, &dir, o);
    EXPECT_TRUE(r.interrupted);
    EXPECT_EQ(t.env_steps(), 50);
  }
  {
    RunDirectory dir = RunDirectory::Open(root + "/split");
    PointEnv env, eval_env;
    Trainer t(dir.config(), &env, &eval_env);
    const double wall = dir.Resume(&t, dir.LatestCheckpoint());
    EXPECT_GE(wall, 0.0);
    TrainInRunDirectory(&t, &dir, {}, wall);
  }
  // Same rows apart from the wall-clock columns (train: wall_s, steps_per_s; eval: wall_s).
  EXPECT_EQ(CsvRows(root + "/split/train.csv", 2), CsvRows(root + "/whole/train.csv", 2));
  EXPECT_EQ(CsvRows(root + "/split/eval.csv", 1), CsvRows(root + "/whole/eval.csv", 1));
}

// A run begun by a build that wrote fewer train.csv columns (here: without low_entropy and
// with high_mean_q moved to the front) resumes under this build's header; each old field stays
// under its own column's name and the column the old build lacked is left empty.
TEST(TrainInRunDirectory, ResumeCarriesRowsOfAnOlderHeaderOverByName) {
  const std::string root = UniqueTempPath("run_header_test");
  fs::remove_all(root);
  const BrhpoConfig c = TinyConfig(Algo::kBrhpo);
  std::atomic<bool> stop{true};
  {
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    RunDirectory dir = RunDirectory::Create(root, c);
    TrainLoopOptions o;
    o.stop = &stop;
    TrainInRunDirectory(&t, &dir, o);
  }
  const auto split = [](const std::string& line) { return SplitCsvLine(line); };
  const std::vector<std::string> rows = CsvRows(root + "/train.csv", 0);
  ASSERT_EQ(rows.size(), 2u);  // header and the first episode
  const std::vector<std::string> names = split(rows[0]), values = split(rows[1]);
  ASSERT_EQ(names.size(), values.size());
  const auto index = [&](const std::string& name) {
    return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  std::string old_header = "high_mean_q", old_row = values[index("high_mean_q")];
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "low_entropy" || names[i] == "high_mean_q") continue;
    old_header += "," + names[i];
    old_row += "," + values[i];
  }
  WriteFileAtomically(root + "/train.csv", old_header + "\n" + old_row + "\n");
  {
    RunDirectory dir = RunDirectory::Open(root);
    PointEnv env, eval_env;
    Trainer t(dir.config(), &env, &eval_env);
    TrainInRunDirectory(&t, &dir, {}, dir.Resume(&t, dir.LatestCheckpoint()));
  }
  const std::vector<std::string> after = CsvRows(root + "/train.csv", 0);
  ASSERT_EQ(after.size(), 5u);
  EXPECT_EQ(after[0], kTrainColumns);
  std::vector<std::string> expected = values;
  expected[index("low_entropy")] = "";
  EXPECT_EQ(split(after[1]), expected);
  EXPECT_EQ(split(after[2]).size(), names.size());
  EXPECT_NE(split(after[2])[index("low_entropy")], "");
  fs::remove_all(root);
}

// A checkpoint is loaded only into the run it belongs to; each refusal names what differs and
// changes nothing.
TEST(Trainer, CheckpointRefusalsNameWhatDiffers) {
  PointEnv env, eval_env;
  Trainer t(TinyConfig(Algo::kBrhpo), &env, &eval_env);
  for (int i = 0; i < 50; ++i) t.Step();
  ASSERT_TRUE(t.at_episode_boundary());
  Checkpoint ckpt;
  t.Save(&ckpt);
  PointEnv env2, eval_env2;
  Trainer flat_t(TinyConfig(Algo::kSac), &env2, &eval_env2);
  for (int i = 0; i < 50; ++i) flat_t.Step();
  Checkpoint flat;
  flat_t.Save(&flat);

  const auto refusal = [](BrhpoConfig c, const Checkpoint& from) -> std::string {
    PointEnv e, ee;
    Trainer other(c, &e, &ee);
    try {
      other.Load(from);
    } catch (const Error& err) {
      EXPECT_EQ(other.env_steps(), 0) << "a refused checkpoint changed the trainer";
      return err.what();
    }
    return "(loaded)";
  };
  BrhpoConfig seed = TinyConfig(Algo::kBrhpo);
  seed.seed = 6;
  EXPECT_NE(refusal(seed, ckpt).find("seed is 5 in the file, 6 in this run"), std::string::npos)
      << refusal(seed, ckpt);
  EXPECT_NE(refusal(TinyConfig(Algo::kNoReg), ckpt)
                .find("algo is 'brhpo' in the file, 'noreg' in this run"),
            std::string::npos);
  BrhpoConfig world = TinyConfig(Algo::kBrhpo);
  world.world = "worlds/PointMaze.yaml";
  EXPECT_NE(refusal(world, ckpt).find("world is 'PointTest' in the file, 'PointMaze' in this run"),
            std::string::npos)
      << refusal(world, ckpt);
  // A flat SAC checkpoint into a BrHPO run (the algo check speaks first), and the agent's own
  // check when only the sections disagree.
  EXPECT_NE(refusal(TinyConfig(Algo::kBrhpo), flat).find("algo is 'sac' in the file"),
            std::string::npos);
  {
    Rng init(1);
    PointEnv e;
    BrhpoAgent agent(TinyConfig(Algo::kBrhpo), EnvSpec::Of(e), init);
    try {
      agent.Load(flat);
      ADD_FAILURE() << "a flat checkpoint loaded into a hierarchical agent";
    } catch (const Error& err) {
      EXPECT_NE(std::string(err.what()).find("checkpoint has no high level"), std::string::npos)
          << err.what();
    }
  }
  // An unknown state version (a newer build's file).
  Checkpoint future = ckpt;
  std::string bytes = future.Get("trainer");
  bytes[0] = static_cast<char>(99);
  future.Put("trainer", bytes);
  EXPECT_NE(refusal(TinyConfig(Algo::kBrhpo), future).find("unsupported trainer state version"),
            std::string::npos);
  // The right run loads it.
  EXPECT_EQ(refusal(TinyConfig(Algo::kBrhpo), ckpt), "(loaded)");
}

}  // namespace
}  // namespace brhpo

namespace brhpo {
namespace {

// Networks that diverge (here a reward scale of 1e30, which overflows the critic's loss) stop the
// run with an error naming the level and the step, before a NaN reaches a metric.
TEST(Trainer, ANonFiniteLossStopsTheRunWithAClearError) {
  for (const char* level : {"low", "high"}) {
    BrhpoConfig c = TinyConfig(Algo::kBrhpo);
    (std::string(level) == "low" ? c.low_reward_scale : c.high_reward_scale) = 1e30f;
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    std::string message = "(no error)";
    try {
      while (t.Step()) {
        if (t.episode_finished()) {
          EXPECT_TRUE(std::isfinite(t.last_episode().updates.low_critic_loss));
          EXPECT_TRUE(std::isfinite(t.last_episode().updates.high_critic_loss));
        }
      }
    } catch (const Error& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(std::string(level) + " level: the update at env step "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("gave a non-finite loss"), std::string::npos) << message;
  }
}

// Each update records its critic's value bound (Sac::ValueBound at the update's temperature),
// whether value_cap is on or not. A healthy run stays below it, at every episode and both
// levels; a critic lifted far above it (here by hand: +1,000 on the output bias of both low
// critics and their targets, for rewards <= 0) is named by CriticDivergenceWarning with its
// level, its mean Q and the bound, and the other level is not.
TEST(Trainer, ACriticAboveItsValueBoundIsNamed) {
  for (Algo algo : {Algo::kBrhpo, Algo::kSac}) {
    SCOPED_TRACE(AlgoName(algo));
    const BrhpoConfig c = TinyConfig(algo);
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    const float low_bound = t.agent().low().ValueBound(0.0f, c.low_alpha);  // alpha fixed here
    // The point's box is [-1, 1]^2: H_max = 2 log 2.
    EXPECT_NEAR(low_bound, c.gamma * c.low_alpha * 2.0f * std::log(2.0f) / (1.0f - c.gamma), 1e-3f);
    int episodes = 0;
    while (t.env_steps() < 100 && t.Step()) {
      if (!t.episode_finished()) continue;
      const EpisodeMetrics& m = t.last_episode();
      ++episodes;
      if (m.updates.low_updates > 0) {
        EXPECT_NEAR(m.updates.low_value_bound / m.updates.low_updates, low_bound, 1e-3f);
      }
      EXPECT_EQ(CriticDivergenceWarning(m, c, false), "");
      EXPECT_EQ(CriticDivergenceWarning(m, c, true), "");
    }
    ASSERT_GE(episodes, 2);
    detail::SacImpl& low = t.agent().low().impl();
    const int out = static_cast<int>(c.hidden_layers);  // the output layer's index
    for (int j = 0; j < 2; ++j) {
      low.critic[j].b(out).array() += 1000.0f;
      low.target[j].b(out).array() += 1000.0f;
    }
    std::string warning, high_warning = "(none)";
    while (t.Step()) {
      if (!t.episode_finished()) continue;
      warning = CriticDivergenceWarning(t.last_episode(), c, false);
      high_warning = CriticDivergenceWarning(t.last_episode(), c, true);
      break;
    }
    const std::string level =
        algo == Algo::kSac ? "the critic's mean Q is +" : "the low-level critic's mean Q is +";
    EXPECT_NE(warning.find(level), std::string::npos) << warning;
    char bound_text[32];
    std::snprintf(bound_text, sizeof(bound_text), "above %+.1f,", low_bound);
    EXPECT_NE(warning.find(bound_text), std::string::npos) << warning;
    EXPECT_NE(warning.find("--set value_cap=true"), std::string::npos) << warning;
    EXPECT_EQ(high_warning, "");
    // With value_cap on, the warning says the cap did not hold (it caps targets, and the
    // critic's own output is still far above them after one episode).
    BrhpoConfig capped = c;
    capped.value_cap = true;
    const std::string capped_warning = CriticDivergenceWarning(t.last_episode(), capped, false);
    EXPECT_NE(capped_warning.find("value_cap is on and did not hold it"), std::string::npos)
        << capped_warning;
  }
}

}  // namespace
}  // namespace brhpo
