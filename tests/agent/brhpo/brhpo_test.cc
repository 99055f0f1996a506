// BrhpoAgent on hand-built subtasks: the low-level bonus with R (Eq. 4, 8), the high-level
// transition (Eq. 2), episode ends inside a subtask, the zero-distance guard, what each variant
// switches, and the flat SAC baseline.
#include "agent/brhpo/brhpo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "tests/agent/brhpo/point_env.h"

namespace brhpo {
namespace {

using testing::PointEnv;

// The paper's literal formulas (the preset); the project's other defaults have tests of their own.
BrhpoConfig SmallConfig(Algo algo) {
  BrhpoConfig c;
  ApplyPreset(&c, "paper");
  c.algo = algo;
  c.k = 4;
  c.lambda1 = 2.0f;
  c.lambda2 = 10.0f;
  c.batch_size = 4;
  c.low_replay = 1000;
  c.high_replay = 100;
  c.hidden_width = 16;
  c.threads = 1;
  c.steps = 1000;
  c.eval_episodes = 1;
  c.record_episodes = 1;
  return c;
}

Eigen::VectorXf Obs(const Eigen::VectorXf& pos, int tag) {
  Eigen::VectorXf o(4);
  o << pos[0], pos[1], static_cast<float>(tag), 0.0f;
  return o;
}

// One scripted subtask: the agent picks a subgoal g at ag0, then the achieved goal moves along
// the straight line towards g, reaching fraction `reach` of the way after `steps` steps. Task
// reward of step j is -(j + 1). Returns the subtask's subgoal; *achieved gets ag_1..ag_steps.
struct Scripted {
  Eigen::VectorXf subgoal;
  std::vector<Eigen::VectorXf> achieved;  // ag_0 .. ag_steps
  bool ended = false;
};

Scripted RunSubtask(BrhpoAgent* agent, const Eigen::VectorXf& ag0, int steps, float reach,
                    bool truncate_at_end, bool terminate_at_end, Rng& rng, int tag_base = 0) {
  Scripted s;
  s.achieved.push_back(ag0);
  Eigen::VectorXf ag = ag0;
  for (int j = 0; j < steps; ++j) {
    agent->Act(Obs(ag, tag_base + j), ag, ActMode::kRandom, rng);
    if (j == 0) s.subgoal = agent->subgoal();
    StepResult r;
    ag = ag0 + (reach * (j + 1) / steps) * (s.subgoal - ag0);
    r.achieved_goal = ag;
    r.observation = Obs(ag, tag_base + j + 1);
    r.reward = -(j + 1.0f);
    r.distance = 1.0f;
    r.truncated = truncate_at_end && j == steps - 1;
    r.terminated = terminate_at_end && j == steps - 1;
    s.achieved.push_back(ag);
    s.ended = agent->Observe(r, /*learn=*/true);
    if (j < steps - 1) {
      EXPECT_FALSE(s.ended) << "subtask ended early at step " << j;
    }
  }
  return s;
}

ResetResult StartAt(const Eigen::VectorXf& ag) {
  ResetResult reset;
  reset.observation = Obs(ag, 0);
  reset.achieved_goal = ag;
  reset.desired_goal = Eigen::Vector2f(2.0f, 2.0f);
  return reset;
}

// Every stored low-level transition by the tag of its observation: (reward, mask).
std::map<int, std::pair<float, float>> StoredLow(const BrhpoAgent& agent, Rng& rng) {
  Batch batch = agent.low_replay().MakeBatch(256);
  agent.low_replay().Sample(rng, &batch);
  std::map<int, std::pair<float, float>> out;
  for (int b = 0; b < batch.size(); ++b) {
    out[static_cast<int>(batch.obs(2, b))] = {batch.reward[b], batch.mask[b]};
  }
  return out;
}

class AgentTest : public ::testing::Test {
 protected:
  PointEnv env_;
  EnvSpec spec_ = EnvSpec::Of(env_);
  Rng init_{1};
  Rng rng_{2};
};

TEST_F(AgentTest, BonusUsesSubtaskReachability) {
  BrhpoAgent agent(SmallConfig(Algo::kBrhpo), spec_, init_);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0.5f, -0.5f);
  agent.BeginEpisode(StartAt(ag0));
  const Scripted s = RunSubtask(&agent, ag0, 4, 0.5f, false, false, rng_);
  ASSERT_TRUE(s.ended);
  // Halfway to the subgoal: R = 0.5 exactly as Eq. 4 defines it.
  const float r = agent.last_subtask().reachability;
  EXPECT_NEAR(r, 0.5f, 1e-5);
  EXPECT_EQ(agent.last_subtask().steps, 4);
  EXPECT_FLOAT_EQ(agent.last_subtask().high_reward, -10.0f);  // -(1 + 2 + 3 + 4)
  EXPECT_TRUE(agent.last_subtask().subgoal.isApprox(ag0 + agent.last_subtask().relative));

  // D_l: four transitions with r_l - lambda2 * R, r_l = -D(psi(s_{t+1}), g).
  ASSERT_EQ(agent.low_replay().size(), 4);
  const auto stored = StoredLow(agent, rng_);
  ASSERT_EQ(stored.size(), 4u);
  for (int j = 0; j < 4; ++j) {
    const float rl = -(s.achieved[j + 1] - s.subgoal).norm();
    EXPECT_NEAR(stored.at(j).first, rl - 10.0f * r, 1e-5) << "step " << j;
    EXPECT_EQ(stored.at(j).second, 1.0f);
  }
  // D_h: one transition (s_0, g-hat, g_rel, sum of task rewards, s_4) with psi(s_0), psi(s_4).
  ASSERT_EQ(agent.high_replay()->size(), 1);
  Batch hb = agent.high_replay()->MakeBatch(1);
  agent.high_replay()->Sample(rng_, &hb);
  EXPECT_FLOAT_EQ(hb.reward[0], -10.0f);
  EXPECT_EQ(hb.obs(2, 0), 0.0f);
  EXPECT_EQ(hb.next_obs(2, 0), 4.0f);
  EXPECT_TRUE(hb.action.col(0).isApprox(agent.last_subtask().relative));
  EXPECT_TRUE(hb.goal.col(0).isApprox(Eigen::Vector2f(2, 2)));
  EXPECT_TRUE(hb.extra.col(0).head(2).isApprox(ag0));
  EXPECT_TRUE(hb.extra.col(0).tail(2).isApprox(s.achieved[4]));
}

TEST_F(AgentTest, EpisodeEndingMidSubtaskUsesTheStateItEndedIn) {
  BrhpoConfig c = SmallConfig(Algo::kBrhpo);
  c.k = 6;
  for (bool terminate : {false, true}) {
    BrhpoAgent agent(c, spec_, init_);
    const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
    agent.BeginEpisode(StartAt(ag0));
    const Scripted s = RunSubtask(&agent, ag0, 3, 0.25f, !terminate, terminate, rng_);
    ASSERT_TRUE(s.ended) << "the episode end must close the subtask";
    EXPECT_EQ(agent.last_subtask().steps, 3);
    EXPECT_NEAR(agent.last_subtask().reachability, 0.75f, 1e-5);
    EXPECT_TRUE(agent.last_subtask().end.isApprox(s.achieved[3]));
    EXPECT_EQ(agent.low_replay().size(), 3);
    const auto stored = StoredLow(agent, rng_);
    // A time limit bootstraps; only a real termination zeroes the mask (last step only).
    EXPECT_EQ(stored.at(2).second, terminate ? 0.0f : 1.0f);
    EXPECT_EQ(stored.at(0).second, 1.0f);
    Batch hb = agent.high_replay()->MakeBatch(1);
    agent.high_replay()->Sample(rng_, &hb);
    EXPECT_EQ(hb.mask[0], terminate ? 0.0f : 1.0f);
    EXPECT_FLOAT_EQ(hb.reward[0], -6.0f);
    EXPECT_FALSE(agent.subtask_open());
  }
}

TEST_F(AgentTest, ZeroInitialDistanceGivesZeroReachability) {
  // A subgoal box so small that every relative subgoal is below reachability_eps.
  EnvSpec spec = spec_;
  spec.subgoal_space.low = Eigen::VectorXf::Constant(2, -1e-8f);
  spec.subgoal_space.high = Eigen::VectorXf::Constant(2, 1e-8f);
  BrhpoAgent agent(SmallConfig(Algo::kBrhpo), spec, init_);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
  agent.BeginEpisode(StartAt(ag0));
  Eigen::VectorXf ag = ag0;
  for (int j = 0; j < 4; ++j) {
    agent.Act(Obs(ag, j), ag, ActMode::kRandom, rng_);
    StepResult r;
    ag = Eigen::Vector2f(0.1f * (j + 1), 0);
    r.achieved_goal = ag;
    r.observation = Obs(ag, j + 1);
    agent.Observe(r, true);
  }
  EXPECT_EQ(agent.last_subtask().reachability, 0.0f);
  const auto stored = StoredLow(agent, rng_);
  // No bonus: the stored reward is r_l itself.
  EXPECT_NEAR(stored.at(3).first, -0.4f, 1e-6);
}

// The same scripted data through every variant: the stored low reward and the regularizer.
TEST_F(AgentTest, EachVariantSwitchesExactlyItsTerms) {
  struct Outcome {
    std::map<int, std::pair<float, float>> low;
    float reg_term = 0;
    Eigen::VectorXf high_action;
  };
  std::map<Algo, Outcome> outcomes;
  std::vector<Scripted> scripts;
  for (Algo algo : {Algo::kBrhpo, Algo::kVanilla, Algo::kNoReg, Algo::kNoBonus, Algo::kReleased}) {
    Rng init(11), rng(12);
    BrhpoAgent agent(SmallConfig(algo), spec_, init);
    scripts.clear();
    Eigen::VectorXf ag0 = Eigen::Vector2f(0.3f, 0.1f);
    agent.BeginEpisode(StartAt(ag0));
    // Five subtasks (D_h then holds a batch of 4), reaching 60 % of the way each time.
    for (int i = 0; i < 5; ++i) {
      scripts.push_back(RunSubtask(&agent, ag0, 4, 0.6f, false, false, rng, 10 * i));
      ag0 = scripts.back().achieved.back();
    }
    for (int u = 0; u < 3; ++u) agent.UpdateAfterStep(4 * (u + 1), rng);
    Outcome& o = outcomes[algo];
    o.low = StoredLow(agent, rng);
    EXPECT_EQ(agent.update_totals().high_updates, 3) << AlgoName(algo);
    o.reg_term = static_cast<float>(agent.update_totals().high_reg_term);
    Rng act(0);
    o.high_action = Eigen::VectorXf(2);
    agent.high()->Act(Obs(Eigen::Vector2f(0, 0), 0), Eigen::Vector2f(2, 2), true, act,
                      o.high_action);
  }
  // Stored low rewards of the first subtask (tags 0..3): R = 0.4 for every subtask.
  const Scripted& s = scripts[0];
  for (int j = 0; j < 4; ++j) {
    const float rl = -(s.achieved[j + 1] - s.subgoal).norm();
    // The scripted subgoals are the same in every variant (same rng, random phase).
    EXPECT_NEAR(outcomes[Algo::kBrhpo].low.at(j).first, rl - 10.0f * 0.4f, 1e-4);
    EXPECT_NEAR(outcomes[Algo::kNoReg].low.at(j).first, rl - 10.0f * 0.4f, 1e-4);
    EXPECT_NEAR(outcomes[Algo::kVanilla].low.at(j).first, rl, 1e-5);
    EXPECT_NEAR(outcomes[Algo::kNoBonus].low.at(j).first, rl, 1e-5);
    // Released: 2 r_l + lambda2 * d(last) / d(after the first step) = 0.4 / 0.85.
    EXPECT_NEAR(outcomes[Algo::kReleased].low.at(j).first, 2 * rl + 10.0f * (0.4f / 0.85f), 1e-4);
  }
  // The regularizer acts only in brhpo and nobonus...
  EXPECT_NE(outcomes[Algo::kBrhpo].reg_term, 0.0f);
  EXPECT_NE(outcomes[Algo::kNoBonus].reg_term, 0.0f);
  EXPECT_EQ(outcomes[Algo::kNoReg].reg_term, 0.0f);
  EXPECT_EQ(outcomes[Algo::kVanilla].reg_term, 0.0f);
  EXPECT_EQ(outcomes[Algo::kReleased].reg_term, 0.0f);
  // ...and it changes the high policy: brhpo and noreg saw identical high-level data.
  EXPECT_FALSE(outcomes[Algo::kBrhpo].high_action.isApprox(outcomes[Algo::kNoReg].high_action));
  EXPECT_TRUE(outcomes[Algo::kNoReg].high_action.isApprox(outcomes[Algo::kVanilla].high_action));
  EXPECT_TRUE(outcomes[Algo::kNoBonus].high_action.isApprox(outcomes[Algo::kBrhpo].high_action));
}

TEST_F(AgentTest, RewardScalesMultiplyOnlyTheStoredRewards) {
  BrhpoConfig c = SmallConfig(Algo::kBrhpo);
  c.low_reward_scale = 0.1f;
  c.high_reward_scale = 0.05f;
  BrhpoAgent agent(c, spec_, init_);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0.5f, -0.5f);
  agent.BeginEpisode(StartAt(ag0));
  const Scripted s = RunSubtask(&agent, ag0, 4, 0.5f, false, false, rng_);
  ASSERT_TRUE(s.ended);
  // R and the subtask's own record are unscaled; D_l holds 0.1 (r_l - lambda2 R), D_h 0.05 r_h.
  const float r = agent.last_subtask().reachability;
  EXPECT_NEAR(r, 0.5f, 1e-5);
  EXPECT_FLOAT_EQ(agent.last_subtask().high_reward, -10.0f);
  const auto stored = StoredLow(agent, rng_);
  for (int j = 0; j < 4; ++j) {
    const float rl = -(s.achieved[j + 1] - s.subgoal).norm();
    EXPECT_NEAR(stored.at(j).first, 0.1f * (rl - 10.0f * r), 1e-5) << "step " << j;
  }
  Batch hb = agent.high_replay()->MakeBatch(1);
  agent.high_replay()->Sample(rng_, &hb);
  EXPECT_FLOAT_EQ(hb.reward[0], -0.5f);
}

TEST_F(AgentTest, SubgoalRangeReplacesTheWorldsBox) {
  BrhpoConfig c = SmallConfig(Algo::kBrhpo);
  c.subgoal_range = 0.25f;
  BrhpoAgent agent(c, spec_, init_);
  EXPECT_TRUE(agent.spec().subgoal_space.high.isApprox(Eigen::Vector2f(0.25f, 0.25f)));
  EXPECT_TRUE(agent.spec().subgoal_space.low.isApprox(Eigen::Vector2f(-0.25f, -0.25f)));
  Eigen::VectorXf ag = Eigen::Vector2f(0.5f, -0.5f);
  agent.BeginEpisode(StartAt(ag));
  float largest = 0;
  for (int i = 0; i < 20; ++i) {
    const Scripted s = RunSubtask(&agent, ag, 4, 0.5f, false, false, rng_, 10 * i);
    largest = std::max(largest, agent.last_subtask().relative.cwiseAbs().maxCoeff());
    ag = s.achieved.back();
  }
  EXPECT_LE(largest, 0.25f);
  EXPECT_GT(largest, 0.1f);
  // The world's own box when the key is 0.
  BrhpoAgent world_box(SmallConfig(Algo::kBrhpo), spec_, init_);
  EXPECT_TRUE(world_box.spec().subgoal_space.high.isApprox(spec_.subgoal_space.high));
}

TEST_F(AgentTest, FlatSacLearnsFromTheTaskRewardOnTheTaskGoal) {
  BrhpoAgent agent(SmallConfig(Algo::kSac), spec_, init_);
  EXPECT_EQ(agent.high(), nullptr);
  EXPECT_EQ(agent.high_replay(), nullptr);
  const Eigen::VectorXf ag0 = Eigen::Vector2f(0, 0);
  agent.BeginEpisode(StartAt(ag0));
  EXPECT_TRUE(agent.subgoal().isApprox(Eigen::Vector2f(2, 2)));
  for (int j = 0; j < 3; ++j) {
    agent.Act(Obs(ag0, j), ag0, ActMode::kRandom, rng_);
    StepResult r;
    r.achieved_goal = ag0;
    r.observation = Obs(ag0, j + 1);
    r.reward = -5.0f - j;
    EXPECT_FALSE(agent.Observe(r, true));
    EXPECT_EQ(agent.low_replay().size(), j + 1);  // stored at once, no subtask buffer
  }
  Batch b = agent.low_replay().MakeBatch(64);
  agent.low_replay().Sample(rng_, &b);
  for (int i = 0; i < b.size(); ++i) {
    EXPECT_FLOAT_EQ(b.reward[i], -5.0f - b.obs(2, i));
    EXPECT_TRUE(b.goal.col(i).isApprox(Eigen::Vector2f(2, 2)));
  }
}

}  // namespace
}  // namespace brhpo
