// The keys for the scales the paper leaves open (agent/brhpo/brhpo_config.h): the normalized
// high level, subgoal clipping, the R clip in the bonus, psi(s) in the observation, physics
// failures that bootstrap, and both levels' hindsight relabelling. Each test compares the
// key on and off on the same scripted data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo.h"
#include "agent/brhpo/brhpo_config.h"
#include "agent/sac/detail_sac.h"
#include "common/error.h"
#include "tests/agent/brhpo/point_env.h"

namespace brhpo {
namespace {

using testing::PointEnv;

BrhpoConfig Paper() {
  BrhpoConfig c;
  ApplyPreset(&c, "paper");
  c.k = 4;
  c.batch_size = 4;
  c.low_replay = 1000;
  c.high_replay = 200;
  c.hidden_width = 16;
  c.threads = 1;
  return c;
}

Eigen::VectorXf Obs(const Eigen::VectorXf& pos, int tag) {
  Eigen::VectorXf o(4);
  o << pos[0], pos[1], static_cast<float>(tag), 0.0f;
  return o;
}

ResetResult StartAt(const Eigen::VectorXf& ag) {
  ResetResult r;
  r.observation = Obs(ag, 0);
  r.achieved_goal = ag;
  r.desired_goal = Eigen::Vector2f(1.5f, 1.5f);
  return r;
}

// Steps the agent (random mode) `steps` times moving the achieved goal by `delta` each step.
// The last step ends the episode when `end` is set. Returns the achieved goals ag_0..ag_steps.
std::vector<Eigen::VectorXf> Drive(BrhpoAgent* agent, Eigen::VectorXf ag, int steps,
                                   const Eigen::Vector2f& delta, bool end, Rng& rng,
                                   bool physics_failed = false) {
  std::vector<Eigen::VectorXf> path{ag};
  for (int j = 0; j < steps; ++j) {
    agent->Act(Obs(ag, j), ag, ActMode::kRandom, rng);
    ag = ag + delta;
    StepResult r;
    r.achieved_goal = ag;
    r.observation = Obs(ag, j + 1);
    r.reward = -(ag - Eigen::Vector2f(1.5f, 1.5f)).norm();
    r.truncated = end && j == steps - 1 && !physics_failed;
    r.physics_failed = end && j == steps - 1 && physics_failed;
    r.terminated = r.physics_failed;  // as the tasks report a failure
    agent->Observe(r, /*learn=*/true, &rng);
    path.push_back(ag);
  }
  return path;
}

class ScalesTest : public ::testing::Test {
 protected:
  PointEnv env_;
  EnvSpec spec_ = EnvSpec::Of(env_);
  Rng init_{1};
  Rng rng_{2};
};

TEST_F(ScalesTest, NormalizedHighLevelActsInUnitBoxAndMapsToTheSubgoalBox) {
  EnvSpec spec = spec_;
  spec.subgoal_space.low = Eigen::Vector2f(0.0f, -8.0f);
  spec.subgoal_space.high = Eigen::Vector2f(4.0f, 8.0f);
  for (bool normalized : {false, true}) {
    BrhpoConfig c = Paper();
    c.high_normalized = normalized;
    Rng init(3), rng(4);
    BrhpoAgent agent(c, spec, init);
    const SacConfig& h = agent.high()->config();
    // The SAC's box, hence its log pi and its target entropy -d, are in [-1, 1] units.
    const Eigen::VectorXf unit_low = Eigen::Vector2f(-1, -1), unit_high = Eigen::Vector2f(1, 1);
    EXPECT_EQ(h.action_low, normalized ? unit_low : spec.subgoal_space.low);
    EXPECT_EQ(h.action_high, normalized ? unit_high : spec.subgoal_space.high);
    EXPECT_EQ(h.ResolvedTargetEntropy(), -2.0f);
    const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
    agent.BeginEpisode(StartAt(ag0));
    Drive(&agent, ag0, 4, Eigen::Vector2f(0.1f, 0), false, rng);
    const Eigen::VectorXf rel = agent.last_subtask().relative;
    EXPECT_GE(rel[0], 0.0f);
    EXPECT_LE(rel[0], 4.0f);
    // D_h holds the SAC's own action: u = (g_rel - center) / half_range when normalized.
    Batch b = agent.high_replay()->MakeBatch(1);
    agent.high_replay()->Sample(rng, &b);
    const Eigen::Vector2f expected =
        normalized ? Eigen::Vector2f((rel[0] - 2.0f) / 2.0f, rel[1] / 8.0f) : Eigen::Vector2f(rel);
    EXPECT_NEAR(b.action(0, 0), expected[0], 1e-5);
    EXPECT_NEAR(b.action(1, 0), expected[1], 1e-5);
    // Acting from the policy maps its tanh output into the box too.
    agent.BeginEpisode(StartAt(ag0));
    agent.Act(Obs(ag0, 0), ag0, ActMode::kExplore, rng);
    const Eigen::VectorXf g = agent.subgoal();
    EXPECT_GE(g[0], 0.0f);
    EXPECT_LE(g[0], 4.0f);
    EXPECT_GE(g[1], -8.0f);
    EXPECT_LE(g[1], 8.0f);
  }
}

TEST_F(ScalesTest, SubgoalsAreClippedToTheWorldsExtent) {
  EnvSpec spec = spec_;
  spec.goal_bounds.low = Eigen::Vector2f(-0.2f, -0.2f);
  spec.goal_bounds.high = Eigen::Vector2f(0.2f, 0.2f);
  int clipped_seen = 0;
  for (bool clip : {false, true}) {
    BrhpoConfig c = Paper();
    c.clip_subgoals = clip;
    Rng init(3), rng(4);
    BrhpoAgent agent(c, spec, init);
    for (int episode = 0; episode < 20; ++episode) {
      const Eigen::VectorXf ag0 = Eigen::Vector2f(0.1f, 0.0f);
      agent.BeginEpisode(StartAt(ag0));
      Drive(&agent, ag0, 4, Eigen::Vector2f(0, 0), true, rng);
      const SubtaskSummary& s = agent.last_subtask();
      const Eigen::VectorXf raw = s.start + s.relative;
      const bool outside = raw.cwiseAbs().maxCoeff() > 0.2f;
      if (clip) {
        EXPECT_LE(s.subgoal.cwiseAbs().maxCoeff(), 0.2f + 1e-6f);
        EXPECT_EQ(s.clipped, outside);
        clipped_seen += s.clipped ? 1 : 0;
      } else {
        EXPECT_TRUE(s.subgoal.isApprox(raw));
        EXPECT_FALSE(s.clipped);
      }
    }
  }
  EXPECT_GT(clipped_seen, 10);  // U(-1, 1) relative subgoals leave a +-0.2 box most times
}

TEST_F(ScalesTest, ClipReachProjectsSubgoalsOntoTheReachBall) {
  EnvSpec spec = spec_;
  spec.goal_reach.center = Eigen::Vector2f(0.5f, 0.0f);
  spec.goal_reach.radius = 0.3f;
  int projected = 0;
  for (bool clip : {false, true}) {
    BrhpoConfig c = Paper();
    c.clip_reach = clip;
    Rng init(3), rng(4);
    BrhpoAgent agent(c, spec, init);
    for (int episode = 0; episode < 20; ++episode) {
      const Eigen::VectorXf ag0 = Eigen::Vector2f(0.6f, 0.0f);
      agent.BeginEpisode(StartAt(ag0));
      Drive(&agent, ag0, 4, Eigen::Vector2f(0, 0), true, rng);
      const SubtaskSummary& s = agent.last_subtask();
      const Eigen::VectorXf raw = s.start + s.relative;
      const float dist = (raw - spec.goal_reach.center).norm();
      if (clip && dist > 0.3f) {
        // The nearest point of the ball: on its surface, in the same direction.
        EXPECT_NEAR((s.subgoal - spec.goal_reach.center).norm(), 0.3f, 1e-5f);
        EXPECT_NEAR((s.subgoal - spec.goal_reach.center)
                        .normalized()
                        .dot((raw - spec.goal_reach.center).normalized()),
                    1.0f, 1e-5f);
        EXPECT_TRUE(s.clipped);
        ++projected;
      } else {
        EXPECT_TRUE(s.subgoal.isApprox(raw));
        EXPECT_FALSE(s.clipped);
      }
    }
  }
  EXPECT_GT(projected, 5);
}

TEST_F(ScalesTest, HighTargetEntropyIsPerSubgoalDimension) {
  BrhpoConfig c = Paper();
  EXPECT_FLOAT_EQ(BrhpoAgent(c, spec_, init_).high()->config().ResolvedTargetEntropy(), -2.0f);
  c.high_target_entropy = 0.25f;
  c.high_auto_entropy = true;
  BrhpoAgent agent(c, spec_, init_);
  EXPECT_FLOAT_EQ(agent.high()->config().ResolvedTargetEntropy(), 0.5f);  // d = 2
  // Only the high level's: the low SAC keeps -action_dim (its box is [-1, 1]^2 here).
  EXPECT_FLOAT_EQ(agent.low().config().ResolvedTargetEntropy(),
                  -static_cast<float>(spec_.action_dim));
}

// low_target_entropy is per action dimension of the box scaled to [-1, 1]: in the env units
// log pi is taken in (torques of +-30 here), target = t * dim + sum_i log h_i.
TEST_F(ScalesTest, LowTargetEntropyIsPerDimensionOfTheUnitBox) {
  EnvSpec spec = spec_;
  spec.action_space.low = Eigen::Vector2f(-30.0f, -30.0f);
  spec.action_space.high = Eigen::Vector2f(30.0f, 30.0f);
  for (Algo algo : {Algo::kBrhpo, Algo::kSac}) {
    BrhpoConfig c = Paper();
    c.algo = algo;
    c.low_auto_entropy = true;
    EXPECT_NEAR(BrhpoAgent(c, spec, init_).low().config().ResolvedTargetEntropy(),
                -2.0f + 2.0f * std::log(30.0f), 1e-5f);
    c.low_target_entropy = 0.5f;
    EXPECT_NEAR(BrhpoAgent(c, spec, init_).low().config().ResolvedTargetEntropy(),
                1.0f + 2.0f * std::log(30.0f), 1e-5f);
  }
}

TEST_F(ScalesTest, HighGammaIsTheHighLevelsDiscountOnly) {
  BrhpoConfig c = Paper();
  EXPECT_FLOAT_EQ(BrhpoAgent(c, spec_, init_).high()->config().gamma, c.gamma);  // 0: gamma
  c.high_gamma = 0.9f;
  BrhpoAgent agent(c, spec_, init_);
  EXPECT_FLOAT_EQ(agent.high()->config().gamma, 0.9f);
  EXPECT_FLOAT_EQ(agent.low().config().gamma, c.gamma);
  c.high_gamma = 1.5f;
  try {
    c.Validate();
    ADD_FAILURE() << "high_gamma 1.5 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("high_gamma"), std::string::npos) << e.what();
  }
}

// low_goal_relative: the low level is given g - psi(s_t) at every step, and D_l stores
// g - psi(s) and g - psi(s') as the goals of s and s'; off, g for both (the paper's). The
// rewards are the same either way.
TEST_F(ScalesTest, LowGoalRelativeFeedsAndStoresTheSubgoalFromWhereTheAgentIs) {
  for (bool relative : {false, true}) {
    BrhpoConfig c = Paper();
    c.low_goal_relative = relative;
    Rng init(3), rng(4);
    BrhpoAgent agent(c, spec_, init);
    const Eigen::VectorXf ag0 = Eigen::Vector2f(0.5f, -0.25f);
    agent.BeginEpisode(StartAt(ag0));
    const auto path = Drive(&agent, ag0, 4, Eigen::Vector2f(0.1f, 0.05f), false, rng);
    const Eigen::VectorXf g = agent.last_subtask().subgoal;
    Batch b = agent.low_replay().MakeBatch(16);
    agent.low_replay().Sample(rng, &b);
    for (int i = 0; i < b.size(); ++i) {
      const int j = static_cast<int>(b.obs(2, i));  // step tag
      const Eigen::VectorXf goal = relative ? Eigen::VectorXf(g - path[j]) : g;
      const Eigen::VectorXf next = relative ? Eigen::VectorXf(g - path[j + 1]) : g;
      EXPECT_TRUE(b.goal.col(i).isApprox(goal, 1e-5)) << relative << " step " << j;
      EXPECT_TRUE(b.next_goal.col(i).isApprox(next, 1e-5)) << relative << " step " << j;
      EXPECT_NEAR(b.reward[i],
                  -(path[j + 1] - g).norm() - c.lambda2 * agent.last_subtask().reachability, 1e-3);
    }
    // Acting: the policy's mean for the goal input above, from a point away from the subtask's
    // start (normalize_obs is off in the paper preset, so the network sees obs as it is).
    agent.BeginEpisode(StartAt(ag0));
    agent.Act(Obs(ag0, 0), ag0, ActMode::kDeterministic, rng);  // opens the subtask
    const Eigen::VectorXf sub = agent.subgoal();
    const Eigen::VectorXf here = Eigen::Vector2f(0.9f, 0.3f);
    const Eigen::VectorXf a = agent.Act(Obs(here, 1), here, ActMode::kDeterministic, rng);
    Eigen::VectorXf expected(a.size());
    const Eigen::VectorXf input = relative ? Eigen::VectorXf(sub - here) : sub;
    agent.low().Act(Obs(here, 1), input, true, rng, expected);
    EXPECT_TRUE(a.isApprox(expected, 1e-6)) << relative;
  }
}

// low_egocentric: the low level sees zeros where the observation holds psi(s), in acting and in
// its updates (its first layers' weights on those inputs never move), and acts the same from
// anywhere for the same offset to its subgoal; the high level still sees the position.
TEST_F(ScalesTest, LowEgocentricHidesThePositionFromTheLowLevelOnly) {
  EnvSpec spec = spec_;
  spec.achieved_in_observation = {0, 1};  // PointEnv's (x, y)
  for (bool egocentric : {false, true}) {
    SCOPED_TRACE(egocentric ? "egocentric" : "relative goals only");
    BrhpoConfig c = Paper();
    c.low_goal_relative = true;
    c.low_egocentric = egocentric;
    Rng init(3), rng(4);
    BrhpoAgent agent(c, spec, init);
    const Eigen::VectorXf offset = Eigen::Vector2f(0.4f, -0.2f);
    const Eigen::VectorXf here = Eigen::Vector2f(0.9f, 0.3f), there = Eigen::Vector2f(-1.2f, 2.0f);
    const Eigen::VectorXf a_here = agent.ActLow(Obs(here, 1), here, here + offset);
    const Eigen::VectorXf a_there = agent.ActLow(Obs(there, 1), there, there + offset);
    EXPECT_EQ(a_here.isApprox(a_there, 1e-4f), egocentric);  // g - psi(s) rounds differently
    // Updates: the weights on inputs 0 and 1 of the low policy and critic stay as drawn.
    const auto& low = agent.low().impl();
    const Eigen::MatrixXf policy0 = low.policy.W(0), critic0 = low.critic[0].W(0);
    const Eigen::MatrixXf high0 = agent.high()->impl().policy.W(0);
    for (int episode = 0; episode < 6; ++episode) {
      const Eigen::VectorXf ag0 = Eigen::Vector2f(0.3f * episode - 1.0f, 0.5f - 0.2f * episode);
      agent.BeginEpisode(StartAt(ag0));
      Drive(&agent, ag0, 8, Eigen::Vector2f(0.1f, 0.05f * episode - 0.1f), true, rng);
    }
    for (int64_t step = 1; step <= 60; ++step) agent.UpdateAfterStep(step, rng);
    ASSERT_GT(agent.low().update_count(), 0);
    for (int col : {0, 1}) {
      EXPECT_EQ(low.policy.W(0).col(col) == policy0.col(col), egocentric) << "policy input " << col;
      EXPECT_EQ(low.critic[0].W(0).col(col) == critic0.col(col), egocentric)
          << "critic input " << col;
    }
    EXPECT_NE(low.policy.W(0).col(2), policy0.col(2));  // the other inputs learn
    ASSERT_GT(agent.high()->update_count(), 0);
    EXPECT_NE(agent.high()->impl().policy.W(0).col(0), high0.col(0));  // the high level sees x
  }
  // Without relative goals, or where the observation does not hold psi(s), it is refused.
  BrhpoConfig c = Paper();
  c.low_egocentric = true;
  Rng init(3);
  EXPECT_THROW(BrhpoAgent(c, spec, init), Error);
  c.low_goal_relative = true;
  try {
    BrhpoAgent agent(c, spec_, init);  // PointEnv declares no position entries
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("low_egocentric"), std::string::npos) << e.what();
  }
}

// One subtask whose achieved goal runs away from a subgoal next to its start (subgoal box
// [0.05, 0.1]^2, R = D(end, g) / D(start, g) > 5), then every low-level reward stored for it
// checked against r_l - lambda2 * r_used(s). Returns the subtask.
SubtaskSummary CheckRunAwayBonus(const BrhpoConfig& c, EnvSpec spec,
                                 const std::function<float(const SubtaskSummary&)>& r_used,
                                 const std::string& what) {
  spec.subgoal_space.low = Eigen::Vector2f(0.05f, 0.05f);
  spec.subgoal_space.high = Eigen::Vector2f(0.1f, 0.1f);
  Rng init(3), rng(4);
  BrhpoAgent agent(c, spec, init);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
  agent.BeginEpisode(StartAt(ag0));
  const auto path = Drive(&agent, ag0, 4, Eigen::Vector2f(-0.5f, -0.5f), false, rng);
  const SubtaskSummary s = agent.last_subtask();
  EXPECT_GT(s.reachability, 5.0f) << what;
  Batch b = agent.low_replay().MakeBatch(64);
  agent.low_replay().Sample(rng, &b);
  for (int i = 0; i < b.size(); ++i) {
    const int j = static_cast<int>(b.obs(2, i));  // step tag
    const float rl = -(path[j + 1] - s.subgoal).norm();
    EXPECT_NEAR(b.reward[i], rl - c.lambda2 * r_used(s), 1e-3) << what;
  }
  return s;
}

TEST_F(ScalesTest, BonusClipsR) {
  for (float r_max : {0.0f, 2.0f}) {
    BrhpoConfig c = Paper();
    c.bonus_r_max = r_max;
    CheckRunAwayBonus(
        c, spec_, [r_max](const SubtaskSummary& s) { return r_max > 0 ? r_max : s.reachability; },
        "r_max " + std::to_string(r_max));
  }
}

// reach_floor: the bonus learns from R with the denominator floored, the reported R (train.csv,
// eval.csv) stays the paper's.
TEST_F(ScalesTest, ReachFloorBoundsTheBonusNotTheReportedR) {
  for (float floor : {0.0f, 1.0f}) {
    BrhpoConfig c = Paper();
    c.reach_floor = floor;
    auto learnt = [floor](const SubtaskSummary& s) {
      const float start = (s.start - s.subgoal).norm(), end = (s.end - s.subgoal).norm();
      return end / std::max(start, floor);
    };
    const SubtaskSummary s = CheckRunAwayBonus(c, spec_, learnt, "floor " + std::to_string(floor));
    const float start = (s.start - s.subgoal).norm(), end = (s.end - s.subgoal).norm();
    ASSERT_LT(start, 0.2f);  // a subgoal inside the floor
    EXPECT_NEAR(s.reachability, end / start, 1e-4) << "the reported R is Eq. 4's";
    if (floor > 0) {
      EXPECT_LT(learnt(s), 0.5f * s.reachability);
    }
  }
}

TEST_F(ScalesTest, ObserveAchievedAppendsPsiToBothLevelsObservations) {
  BrhpoConfig c = Paper();
  c.observe_achieved = true;
  BrhpoAgent agent(c, spec_, init_);
  EXPECT_EQ(agent.low().config().obs_dim, 6);
  EXPECT_EQ(agent.high()->config().obs_dim, 6);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0.25f, -0.5f);
  agent.BeginEpisode(StartAt(ag0));
  const auto path = Drive(&agent, ag0, 4, Eigen::Vector2f(0.1f, 0.2f), false, rng_);
  Batch b = agent.low_replay().MakeBatch(32);
  agent.low_replay().Sample(rng_, &b);
  for (int i = 0; i < b.size(); ++i) {
    const int j = static_cast<int>(b.obs(2, i));
    EXPECT_NEAR(b.obs(4, i), path[j][0], 1e-6);
    EXPECT_NEAR(b.obs(5, i), path[j][1], 1e-6);
    EXPECT_NEAR(b.next_obs(4, i), path[j + 1][0], 1e-6);
    EXPECT_NEAR(b.next_obs(5, i), path[j + 1][1], 1e-6);
  }
  Batch h = agent.high_replay()->MakeBatch(1);
  agent.high_replay()->Sample(rng_, &h);
  EXPECT_NEAR(h.obs(4, 0), ag0[0], 1e-6);
  EXPECT_NEAR(h.next_obs(5, 0), path[4][1], 1e-6);
}

// normalize_obs: the networks see clip((x - mean) / std), so an agent fed the observations in
// other units (x' = 40 x + 3 on every entry) acts as one fed x, after the same data and the
// same updates; without it the two differ. Goals stay in task units on both.
TEST_F(ScalesTest, NormalizedObservationsMakeTheAgentIndifferentToTheObservationsUnits) {
  auto run = [&](bool normalize, float scale, float shift) {
    BrhpoConfig c = Paper();
    c.normalize_obs = normalize;
    Rng init(5), rng(6);
    BrhpoAgent agent(c, spec_, init);
    auto units = [&](const Eigen::VectorXf& o) {
      return Eigen::VectorXf((scale * o.array() + shift).matrix());
    };
    Eigen::VectorXf ag = Eigen::Vector2f(0.0f, 0.0f);
    ResetResult start = StartAt(ag);
    start.observation = units(start.observation);
    agent.BeginEpisode(start);
    for (int j = 0; j < 24; ++j) {
      agent.Act(units(Obs(ag, j % 5)), ag, ActMode::kRandom, rng);
      ag = ag + Eigen::Vector2f(0.05f, 0.1f * std::sin(0.7f * j));
      StepResult r;
      r.achieved_goal = ag;
      r.observation = units(Obs(ag, (j + 1) % 5));
      r.reward = -(ag - Eigen::Vector2f(1.5f, 1.5f)).norm();
      r.truncated = j == 23;
      agent.Observe(r, /*learn=*/true, &rng);
      agent.UpdateAfterStep(j + 1, rng);
    }
    agent.BeginEpisode(start);
    Rng act(7);
    return Eigen::VectorXf(agent.Act(units(Obs(Eigen::Vector2f(0.3f, 0.2f), 2)),
                                     Eigen::Vector2f(0.3f, 0.2f), ActMode::kDeterministic, act));
  };
  const Eigen::VectorXf plain = run(true, 1.0f, 0.0f);
  const Eigen::VectorXf other_units = run(true, 40.0f, 3.0f);
  ASSERT_EQ(plain.size(), 2);
  EXPECT_LT((plain - other_units).cwiseAbs().maxCoeff(), 1e-5f)
      << plain.transpose() << " vs " << other_units.transpose();
  const Eigen::VectorXf raw = run(false, 1.0f, 0.0f);
  const Eigen::VectorXf raw_other_units = run(false, 40.0f, 3.0f);
  EXPECT_GT((raw - raw_other_units).cwiseAbs().maxCoeff(), 1e-2f);
}

// The statistics travel with the checkpoint, and a checkpoint of the other kind is refused.
TEST_F(ScalesTest, NormalizerStatisticsAreCheckpointedAndAMismatchIsRefused) {
  BrhpoConfig c = Paper();
  c.normalize_obs = true;
  BrhpoAgent agent(c, spec_, init_);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0.25f, -0.5f);
  agent.BeginEpisode(StartAt(ag0));
  Drive(&agent, ag0, 8, Eigen::Vector2f(0.3f, 0.2f), true, rng_);
  Checkpoint ck;
  agent.Save(&ck);
  ASSERT_TRUE(ck.Has("obs_norm"));
  Rng init2(9);
  BrhpoAgent back(c, spec_, init2);
  back.Load(ck);
  Rng a1(3), a2(3);
  agent.BeginEpisode(StartAt(ag0));
  back.BeginEpisode(StartAt(ag0));
  const Eigen::VectorXf o = Obs(Eigen::Vector2f(2.0f, 1.0f), 3);
  EXPECT_EQ(Eigen::VectorXf(agent.Act(o, ag0, ActMode::kDeterministic, a1)),
            Eigen::VectorXf(back.Act(o, ag0, ActMode::kDeterministic, a2)));

  BrhpoConfig raw = c;
  raw.normalize_obs = false;
  BrhpoAgent plain(raw, spec_, init2);
  try {
    plain.Load(ck);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "error: obs_norm: checkpoint has observation statistics but this agent does not "
              "normalize (normalize_obs=false)");
  }
  Checkpoint raw_ck;
  plain.Save(&raw_ck);
  try {
    back.Load(raw_ck);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "error: obs_norm: checkpoint has no observation statistics (was it trained "
              "without normalize_obs?)");
  }
}

// value_cap gives both levels' SACs reward_max = 0 (every reward here is <= 0), and the
// released variant, whose coded bonus is positive, refuses it.
TEST_F(ScalesTest, ValueCapSetsRewardMaxZeroOnBothLevels) {
  for (bool cap : {false, true}) {
    BrhpoConfig c = Paper();
    c.value_cap = cap;
    BrhpoAgent agent(c, spec_, init_);
    ASSERT_NE(agent.high(), nullptr);
    const std::vector<const Sac*> levels = {&agent.low(), agent.high()};
    for (const Sac* sac : levels) {
      EXPECT_EQ(sac->config().reward_max.has_value(), cap);
      if (cap) {
        EXPECT_EQ(*sac->config().reward_max, 0.0f);
      }
    }
  }
  BrhpoConfig released = Paper();
  released.algo = Algo::kReleased;
  released.value_cap = true;
  try {
    released.Validate();
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "error: value_cap: cannot be used with algo=released (its coded low reward is "
              "positive; set value_cap=false)");
  }
}

TEST_F(ScalesTest, PhysicsFailureBootstrapsUnlessFailureTerminal) {
  for (bool terminal : {false, true}) {
    BrhpoConfig c = Paper();
    c.failure_terminal = terminal;
    Rng init(3), rng(4);
    BrhpoAgent agent(c, spec_, init);
    const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
    agent.BeginEpisode(StartAt(ag0));
    Drive(&agent, ag0, 3, Eigen::Vector2f(0.1f, 0), true, rng, /*physics_failed=*/true);
    Batch b = agent.low_replay().MakeBatch(64);
    agent.low_replay().Sample(rng, &b);
    for (int i = 0; i < b.size(); ++i) {
      const bool last = b.obs(2, i) == 2.0f;
      EXPECT_EQ(b.mask[i], last && terminal ? 0.0f : 1.0f);
    }
    Batch h = agent.high_replay()->MakeBatch(1);
    agent.high_replay()->Sample(rng, &h);
    EXPECT_EQ(h.mask[0], terminal ? 0.0f : 1.0f);
  }
}

TEST_F(ScalesTest, HindsightCopiesUseReachedGoalsAndTheTaskReward) {
  BrhpoConfig c = Paper();
  c.high_relabel = 3;
  BrhpoAgent agent(c, spec_, init_);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
  agent.BeginEpisode(StartAt(ag0));
  // Two subtasks of k = 4 steps, then the episode ends after 2 more (a third, short subtask).
  const auto path = Drive(&agent, ag0, 10, Eigen::Vector2f(0.1f, -0.05f), true, rng_);
  // 3 originals during the episode, 3 copies each at its end.
  ASSERT_EQ(agent.high_replay()->size(), 3 + 3 * 3);
  Batch b = agent.high_replay()->MakeBatch(256);
  agent.high_replay()->Sample(rng_, &b);
  const Eigen::Vector2f task_goal(1.5f, 1.5f);
  int relabelled = 0;
  for (int i = 0; i < b.size(); ++i) {
    const int start = static_cast<int>(b.obs(2, i));  // the subtask's first step
    const int end = static_cast<int>(b.next_obs(2, i));
    const Eigen::Vector2f g(b.goal(0, i), b.goal(1, i));
    float expected = 0.0f;
    for (int t = start + 1; t <= end; ++t) expected -= (path[t] - g).norm();
    EXPECT_NEAR(b.reward[i], expected, 1e-4);
    EXPECT_EQ(b.next_goal.col(i), b.goal.col(i));
    if (g.isApprox(task_goal)) continue;
    ++relabelled;
    // g' is psi(s_t) for a t from the subtask's end to the episode's end.
    bool found = false;
    for (int t = end; t <= 10; ++t) found = found || (path[t] - g).norm() < 1e-6f;
    EXPECT_TRUE(found) << "start " << start << " goal " << g.transpose();
  }
  EXPECT_GT(relabelled, b.size() / 2);
  // Off: only the originals.
  BrhpoConfig off = Paper();
  Rng init(1), rng(2);
  BrhpoAgent plain(off, spec_, init);
  plain.BeginEpisode(StartAt(ag0));
  Drive(&plain, ag0, 10, Eigen::Vector2f(0.1f, -0.05f), true, rng);
  EXPECT_EQ(plain.high_replay()->size(), 3);
}

TEST_F(ScalesTest, LowHindsightCopiesUseLaterPointsOfTheSameSubtask) {
  BrhpoConfig c = Paper();
  c.low_relabel = 2;
  const float lambda2 = c.EffectiveLambda2();
  ASSERT_GT(lambda2, 0.0f);
  BrhpoAgent agent(c, spec_, init_);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
  agent.BeginEpisode(StartAt(ag0));
  // Subtasks of k = 4 steps: [0, 4], [4, 8], [8, 10] (the episode ends after 10 steps).
  const auto path = Drive(&agent, ag0, 10, Eigen::Vector2f(0.1f, -0.05f), true, rng_);
  ASSERT_EQ(agent.low_replay().size(), 10 * (1 + 2));
  Batch b = agent.low_replay().MakeBatch(512);
  agent.low_replay().Sample(rng_, &b);
  int relabelled = 0, reached = 0;
  for (int i = 0; i < b.size(); ++i) {
    const int j = static_cast<int>(b.obs(2, i));  // the transition's step
    ASSERT_EQ(static_cast<int>(b.next_obs(2, i)), j + 1);
    const Eigen::Vector2f g(b.goal(0, i), b.goal(1, i));
    EXPECT_EQ(b.next_goal.col(i), b.goal.col(i));
    int t = -1;
    for (int s = 0; s <= 10; ++s) t = (path[s] - g).norm() < 1e-6f ? s : t;
    if (t < 0) continue;  // an original: a random subgoal off the path
    ++relabelled;
    const int start = 4 * (j / 4), end = std::min(start + 4, 10);
    // g' is psi(s_t) of a later step of the same subtask.
    EXPECT_GT(t, j);
    EXPECT_LE(t, end);
    // Eq. 8 for g': -D(psi(s_j+1), g') - lambda2 * D(psi(end), g') / D(psi(start), g').
    const float r = (path[end] - g).norm() / (path[start] - g).norm();
    EXPECT_NEAR(b.reward[i], -(path[j + 1] - g).norm() - lambda2 * r, 1e-4f)
        << "step " << j << " goal step " << t;
    if (t == j + 1) {
      ++reached;
      EXPECT_LE(b.reward[i], 0.0f);
    }
  }
  EXPECT_GT(relabelled, b.size() / 2);
  EXPECT_GT(reached, 0);
  // Off: only the originals.
  BrhpoConfig off = Paper();
  Rng init(1), rng(2);
  BrhpoAgent plain(off, spec_, init);
  plain.BeginEpisode(StartAt(ag0));
  Drive(&plain, ag0, 10, Eigen::Vector2f(0.1f, -0.05f), true, rng);
  EXPECT_EQ(plain.low_replay().size(), 10);
}

// One scripted step from step j at *ag: the agent acts (random mode), the point moves by delta
// and is down after it when `fallen`. Returns what Observe returns (the subtask ended).
bool StepDown(BrhpoAgent* agent, Eigen::VectorXf* ag, int j, const Eigen::Vector2f& delta,
              bool fallen, bool truncated, bool learn, Rng& rng) {
  agent->Act(Obs(*ag, j), *ag, ActMode::kRandom, rng);
  *ag = *ag + delta;
  StepResult r;
  r.achieved_goal = *ag;
  r.observation = Obs(*ag, j + 1);
  r.reward = -(*ag - Eigen::Vector2f(1.5f, 1.5f)).norm();
  r.fallen = fallen;
  r.truncated = truncated;
  return agent->Observe(r, learn, &rng);
}

// upright_bonus: the policy that moves the joints (the low level, the flat SAC) is paid the
// bonus for every step the robot is up, originals and hindsight copies alike; the high level's
// reward stays the task's, and value_cap raises the low level's Q_max by the bonus.
TEST_F(ScalesTest, UprightBonusPaysTheJointPolicyForStepsUpOnly) {
  EnvSpec spec = spec_;
  spec.counts_falls = true;
  const float bonus = 3.0f;
  for (Algo algo : {Algo::kBrhpo, Algo::kSac}) {
    SCOPED_TRACE(AlgoName(algo));
    std::vector<std::unique_ptr<BrhpoAgent>> agents;
    for (float b : {0.0f, bonus}) {
      BrhpoConfig c = Paper();
      c.algo = algo;
      c.low_relabel = 2;
      c.upright_bonus = b;
      Rng init(3), rng(4);
      agents.push_back(std::make_unique<BrhpoAgent>(c, spec, init));
      BrhpoAgent& agent = *agents.back();
      Eigen::VectorXf ag = Eigen::Vector2f(0, 0);
      agent.BeginEpisode(StartAt(ag));
      // 8 steps (two subtasks): the robot is down after steps 2, 3 and 6.
      for (int j = 0; j < 8; ++j) {
        StepDown(&agent, &ag, j, Eigen::Vector2f(0.1f, 0.05f), j == 2 || j == 3 || j == 6, j == 7,
                 /*learn=*/true, rng);
      }
    }
    const ReplayBuffer& without = agents[0]->low_replay();
    const ReplayBuffer& with = agents[1]->low_replay();
    ASSERT_EQ(without.size(), with.size());
    ASSERT_EQ(with.size(), algo == Algo::kSac ? 8 : 8 * 3);
    Rng pick_a(5), pick_b(5);
    Batch a = without.MakeBatch(256), b = with.MakeBatch(256);
    without.Sample(pick_a, &a);
    with.Sample(pick_b, &b);
    int up = 0, down = 0;
    for (int i = 0; i < b.size(); ++i) {
      ASSERT_EQ(a.obs.col(i), b.obs.col(i));
      ASSERT_EQ(a.goal.col(i), b.goal.col(i));
      const int j = static_cast<int>(b.obs(2, i));
      const bool fallen = j == 2 || j == 3 || j == 6;
      EXPECT_NEAR(b.reward[i] - a.reward[i], fallen ? 0.0f : bonus, 1e-4f) << "step " << j;
      (fallen ? down : up) += 1;
    }
    EXPECT_GT(up, 0);
    EXPECT_GT(down, 0);
    if (algo == Algo::kBrhpo) {
      Rng pick_c(6), pick_d(6);
      Batch ha = agents[0]->high_replay()->MakeBatch(64),
            hb = agents[1]->high_replay()->MakeBatch(64);
      agents[0]->high_replay()->Sample(pick_c, &ha);
      agents[1]->high_replay()->Sample(pick_d, &hb);
      EXPECT_EQ(ha.reward, hb.reward) << "the high level learns from the task's rewards";
    }
  }
  // With value_cap, the low level's Q_max counts the bonus; the high level's does not.
  BrhpoConfig capped = Paper();
  capped.value_cap = true;
  capped.upright_bonus = bonus;
  BrhpoAgent agent(capped, spec, init_);
  EXPECT_EQ(*agent.low().config().reward_max, bonus);
  EXPECT_EQ(*agent.high()->config().reward_max, 0.0f);
  // The stored reward is low_reward_scale * (r + bonus), and so is its bound.
  capped.low_reward_scale = 2.0f;
  BrhpoAgent scaled(capped, spec, init_);
  EXPECT_EQ(*scaled.low().config().reward_max, 2.0f * bonus);
}

// fall_terminal: the fall closes the subtask and the episode; the low level's transition into
// it is terminal, the high level's bootstraps; in evaluation (learn = false) nothing ends.
TEST_F(ScalesTest, FallTerminalStopsTheLowLevelsBootstrapOnly) {
  EnvSpec spec = spec_;
  spec.counts_falls = true;
  for (bool terminal : {false, true}) {
    SCOPED_TRACE(terminal ? "fall_terminal" : "off");
    BrhpoConfig c = Paper();
    c.upright_bonus = 1.0f;
    c.fall_terminal = terminal;
    Rng init(3), rng(4);
    BrhpoAgent agent(c, spec, init);
    for (bool learn : {true, false}) {
      Eigen::VectorXf ag = Eigen::Vector2f(0, 0);
      agent.BeginEpisode(StartAt(ag));
      // k = 4; the robot falls at the second step.
      for (int j = 0; j < 2; ++j) {
        const bool ended =
            StepDown(&agent, &ag, j, Eigen::Vector2f(0.1f, 0.0f), j == 1, false, learn, rng);
        EXPECT_EQ(ended, j == 1 && terminal && learn) << "step " << j;
      }
    }
    ASSERT_EQ(agent.low_replay().size(), terminal ? 2 : 0);
    if (!terminal) continue;
    Batch b = agent.low_replay().MakeBatch(64);
    agent.low_replay().Sample(rng, &b);
    for (int i = 0; i < b.size(); ++i) {
      EXPECT_EQ(b.mask[i], b.obs(2, i) == 1.0f ? 0.0f : 1.0f);
    }
    ASSERT_EQ(agent.high_replay()->size(), 1 + c.high_relabel);
    Batch h = agent.high_replay()->MakeBatch(8);
    agent.high_replay()->Sample(rng, &h);
    for (int i = 0; i < h.size(); ++i) EXPECT_EQ(h.mask[i], 1.0f);
  }
}

TEST_F(ScalesTest, UprightBonusNeedsAWorldThatCountsFalls) {
  BrhpoConfig c = Paper();
  c.upright_bonus = 1.0f;
  ASSERT_FALSE(spec_.counts_falls);
  try {
    BrhpoAgent agent(c, spec_, init_);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("upright_bonus: needs a world that counts falls"),
              std::string::npos)
        << e.what();
  }
  env_.set_fall_below(-1.0f);
  EXPECT_TRUE(EnvSpec::Of(env_).counts_falls);
  BrhpoAgent accepted(c, EnvSpec::Of(env_), init_);
  c.upright_bonus = -1.0f;
  EXPECT_THROW(c.Validate(), Error);
  EXPECT_THROW(SetConfigValue(&c, "upright_bonus", "-2"), Error);
  SetConfigValue(&c, "upright_bonus", "5");
  EXPECT_EQ(c.upright_bonus, 5.0f);
  EXPECT_EQ(GetConfigValue(c, "upright_bonus"), "5");
}

}  // namespace
}  // namespace brhpo
