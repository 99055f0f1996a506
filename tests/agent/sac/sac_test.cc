// SAC: loss values and gradients against the double reference, the target update, alpha
// tuning, determinism, save/load and input checks.
#include "agent/sac/sac.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "agent/sac/detail_sac.h"
#include "agent/sac/replay_buffer.h"
#include "common/error.h"
#include "tests/agent/sac/reference.h"

namespace brhpo {
namespace {

SacConfig SmallConfig() {
  SacConfig c;
  c.obs_dim = 3;
  c.goal_dim = 2;
  c.action_dim = 2;
  c.hidden = {8, 7};
  c.batch_size = 6;
  c.action_low = Eigen::Vector2f(-1.0f, 0.0f);
  c.action_high = Eigen::Vector2f(1.0f, 4.0f);
  return c;
}

Batch RandomBatch(const SacConfig& c, Rng& rng, int extra_dim = 0) {
  Batch b(c.obs_dim, c.goal_dim, c.action_dim, extra_dim, c.batch_size);
  auto fill = [&](auto& m, double scale) {
    for (int64_t i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(scale * rng.Normal());
  };
  fill(b.obs, 1);
  fill(b.goal, 1);
  fill(b.next_obs, 1);
  fill(b.next_goal, 1);
  fill(b.reward, 1);
  fill(b.extra, 1);
  for (int s = 0; s < b.size(); ++s) {
    b.mask[s] = s % 3 == 0 ? 0.0f : 1.0f;  // some real terminations
    for (int i = 0; i < c.action_dim; ++i) {
      const float lo = c.action_low[i], hi = c.action_high[i];
      b.action(i, s) = static_cast<float>(rng.Uniform(lo, hi));
    }
  }
  return b;
}

// Perturbs the critics and targets away from each other (fresh targets equal the critics).
void Scramble(detail::SacImpl& m, Rng& rng) {
  for (auto* net : {&m.critic[0], &m.critic[1], &m.target[0], &m.target[1], &m.policy}) {
    for (int64_t i = 0; i < net->num_params(); ++i) net->params()[i] += 0.2f * rng.Normal();
  }
}

// extra(a) = lambda / B * sum_b sum_i (a_ib - e_ib)^2 with e from batch.extra.
class QuadraticExtra : public ActorExtraTerm {
 public:
  explicit QuadraticExtra(double lambda) : lambda_(lambda) {}
  float Evaluate(const Eigen::MatrixXf& actions, const Batch& batch,
                 Eigen::MatrixXf* grad) override {
    const float scale = static_cast<float>(lambda_ / batch.size());
    *grad = 2.0f * scale * (actions - batch.extra);
    return scale * (actions - batch.extra).squaredNorm();
  }
  double Reference(const Eigen::MatrixXd& actions, const Batch& batch) const {
    return lambda_ / batch.size() * (actions - batch.extra.cast<double>()).squaredNorm();
  }

 private:
  double lambda_;
};

double Fd(const std::function<double(const testing::RefParams&)>& f, testing::RefParams p,
          Eigen::VectorXd testing::RefParams::*member, int64_t i, double h = 1e-6) {
  Eigen::VectorXd& v = p.*member;
  const double x = v[i];
  v[i] = x + h;
  const double up = f(p);
  v[i] = x - h;
  const double down = f(p);
  return (up - down) / (2 * h);
}

TEST(SacTest, CriticLossValueAndGradientMatchTheReference) {
  Rng rng(11);
  SacConfig c = SmallConfig();
  c.threads = 1;
  Sac sac(c, rng);
  auto& m = sac.impl();
  Scramble(m, rng);
  const Batch batch = RandomBatch(c, rng);
  m.DrawNoise(rng);
  const SacUpdateStats st = m.Step(batch, nullptr, /*apply=*/false);
  const testing::RefParams p0(m);
  const double ref = testing::RefCriticLoss(m, p0, batch);
  EXPECT_NEAR(st.critic_loss, ref, 1e-4 * std::max(1.0, std::abs(ref)));
  auto loss = [&](const testing::RefParams& p) { return testing::RefCriticLoss(m, p, batch); };
  // d L_Q / d critic 1 (c1 is a member-of-array; perturb through a copy).
  for (int j = 0; j < 2; ++j) {
    for (int64_t i = 0; i < m.critic[j].num_params(); ++i) {
      testing::RefParams up = p0, down = p0;
      up.critic[j][i] += 1e-6;
      down.critic[j][i] -= 1e-6;
      const double fd = (loss(up) - loss(down)) / 2e-6;
      EXPECT_NEAR(m.critic[j].grads()[i], fd, 2e-4 + 2e-3 * std::abs(fd))
          << "critic " << j << " param " << i;
    }
  }
}

TEST(SacTest, ActorLossValueAndGradientWithExtraTermMatchTheReference) {
  Rng rng(12);
  SacConfig c = SmallConfig();
  c.alpha = 0.3f;
  c.threads = 1;
  Sac sac(c, rng);
  auto& m = sac.impl();
  Scramble(m, rng);
  const Batch batch = RandomBatch(c, rng, /*extra_dim=*/c.action_dim);
  QuadraticExtra extra(0.7);
  m.DrawNoise(rng);
  const SacUpdateStats st = m.Step(batch, &extra, /*apply=*/false);
  const testing::RefParams p0(m);
  auto ref_extra = [&](const Eigen::MatrixXd& a) { return extra.Reference(a, batch); };
  const double ref = testing::RefActorLoss(m, p0, batch, ref_extra);
  EXPECT_NEAR(st.actor_loss, ref, 1e-4 * std::max(1.0, std::abs(ref)));
  EXPECT_GT(st.extra_term, 0.0f);
  auto loss = [&](const testing::RefParams& p) {
    return testing::RefActorLoss(m, p, batch, ref_extra);
  };
  for (int64_t i = 0; i < m.policy.num_params(); ++i) {
    const double fd = Fd(loss, p0, &testing::RefParams::policy, i);
    EXPECT_NEAR(m.policy.grads()[i], fd, 2e-4 + 2e-3 * std::abs(fd)) << "policy param " << i;
  }
  // Without the extra term the gradient differs (the hook really reaches the policy).
  const Eigen::VectorXf with_extra = m.policy.grads();
  m.Step(batch, nullptr, false);
  EXPECT_GT((m.policy.grads() - with_extra).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST(SacTest, TargetUpdateIsPolyakEverySecondStep) {
  Rng rng(13);
  SacConfig c = SmallConfig();
  Sac sac(c, rng);
  auto& m = sac.impl();
  Scramble(m, rng);
  const Batch batch = RandomBatch(c, rng);
  const Eigen::VectorXf t0 = m.target[0].params(), t1 = m.target[1].params();
  sac.Update(batch, rng);
  EXPECT_EQ(m.target[0].params(), t0);  // update 1: no target update
  EXPECT_EQ(m.target[1].params(), t1);
  sac.Update(batch, rng);
  const float tau = c.tau;
  for (int j = 0; j < 2; ++j) {
    const Eigen::VectorXf& before = j == 0 ? t0 : t1;
    for (int64_t i = 0; i < before.size(); ++i) {
      const double expected = tau * double(m.critic[j].params()[i]) + (1 - tau) * double(before[i]);
      ASSERT_NEAR(m.target[j].params()[i], expected, 1e-6 * (1 + std::abs(expected))) << i;
    }
  }
  EXPECT_EQ(sac.update_count(), 2);
}

// Truncation-aware targets: mask 0 (a real termination) gives y = r exactly, whatever the target
// critics say; mask 1 (an ordinary step or a time-limit truncation) bootstraps from them.
TEST(SacTest, MaskZeroStopsTheBootstrapAndMaskOneBootstraps) {
  Rng rng(18);
  SacConfig c = SmallConfig();
  c.threads = 1;
  Sac sac(c, rng);
  auto& m = sac.impl();
  Scramble(m, rng);
  const Batch batch = RandomBatch(c, rng);  // mask 0 at samples 0 and 3
  m.DrawNoise(rng);
  m.Step(batch, nullptr, /*apply=*/false);
  const Eigen::RowVectorXf y0 = m.y;
  const float alpha = sac.alpha();
  for (int s = 0; s < batch.size(); ++s) {
    const float q1 = m.target_work[0].output()(0, s), q2 = m.target_work[1].output()(0, s);
    const float boot = std::min(q1, q2) - alpha * m.sample_next.log_prob[s];
    if (batch.mask[s] == 0.0f) {
      EXPECT_EQ(y0[s], batch.reward[s]) << s;
    } else {
      EXPECT_NEAR(y0[s], batch.reward[s] + c.gamma * boot, 1e-5f) << s;
      EXPECT_GT(std::abs(y0[s] - batch.reward[s]), 1e-3f) << s;
    }
  }
  // Other target critics move y only where the mask is 1.
  for (int j = 0; j < 2; ++j) m.target[j].params().array() += 0.05f;
  m.Step(batch, nullptr, /*apply=*/false);
  for (int s = 0; s < batch.size(); ++s) {
    if (batch.mask[s] == 0.0f) {
      EXPECT_EQ(m.y[s], y0[s]) << s;
    } else {
      EXPECT_NE(m.y[s], y0[s]) << s;
    }
  }
}

// reward_max caps the bootstrapped min_j Q'_j at (reward_max + gamma alpha H_max) / (1 - gamma)
// with H_max = sum_i log(2 h_i); the fraction capped is reported. Placing the cap between the
// batch's smallest and largest Q' values must cap exactly those above it, and leave the rest.
TEST(SacTest, RewardMaxCapsTheBootstrappedValueAndCountsTheCappedShare) {
  Rng rng(21);
  SacConfig c = SmallConfig();  // box [-1, 1] x [0, 4]: H_max = log 2 + log 4
  c.threads = 1;
  Sac plain(c, rng);
  auto& p = plain.impl();
  Scramble(p, rng);
  const Batch batch = RandomBatch(c, rng);
  Rng noise(5);
  p.DrawNoise(noise);
  const SacUpdateStats uncapped = p.Step(batch, nullptr, /*apply=*/false);
  EXPECT_EQ(uncapped.value_capped, 0.0f);
  std::vector<float> boot(batch.size());
  for (int s = 0; s < batch.size(); ++s) {
    boot[s] = std::min(p.target_work[0].output()(0, s), p.target_work[1].output()(0, s));
  }
  std::vector<float> sorted = boot;
  std::sort(sorted.begin(), sorted.end());
  const float q_max = 0.5f * (sorted[2] + sorted[3]);  // 3 of the 6 samples lie above it
  const float alpha = plain.alpha();
  const float h_max = std::log(2.0f) + std::log(4.0f);
  // reward_max such that Q_max lands at q_max.
  SacConfig capped_config = c;
  capped_config.reward_max = q_max * (1.0f - c.gamma) - c.gamma * alpha * h_max;
  Rng same(21);
  Sac capped(capped_config, same);
  auto& q = capped.impl();
  q.critic[0] = p.critic[0];
  q.critic[1] = p.critic[1];
  q.target[0] = p.target[0];
  q.target[1] = p.target[1];
  q.policy = p.policy;
  Rng noise2(5);
  q.DrawNoise(noise2);
  const SacUpdateStats stats = q.Step(batch, nullptr, /*apply=*/false);
  EXPECT_NEAR(stats.value_capped, 0.5f, 1e-6f);
  EXPECT_NEAR(capped.ValueBound(*capped_config.reward_max, alpha), q_max,
              1e-4f * (1.0f + std::abs(q_max)));
  for (int s = 0; s < batch.size(); ++s) {
    const float entropy_part = -alpha * q.sample_next.log_prob[s];
    const float expect =
        batch.reward[s] + c.gamma * batch.mask[s] * (std::min(boot[s], q_max) + entropy_part);
    EXPECT_NEAR(q.y[s], expect, 2e-4f * (1.0f + std::abs(expect))) << s;
    if (batch.mask[s] == 1.0f && boot[s] > q_max) {
      EXPECT_LT(q.y[s], p.y[s]) << s;
    }
    if (boot[s] <= q_max) {
      EXPECT_EQ(q.y[s], p.y[s]) << s;
    }
  }
  SacConfig bad = c;
  bad.reward_max = std::nanf("");
  EXPECT_THROW(bad.Validate(), Error);
  bad.reward_max = 0.0f;
  bad.gamma = 1.0f;
  EXPECT_THROW(bad.Validate(), Error);
}

// The targets move on updates 2, 4, 6 (interval 2, the paper) or 3, 6 (interval 3) only.
TEST(SacTest, TargetUpdatesFollowTheInterval) {
  for (int interval : {2, 3}) {
    Rng rng(19);
    SacConfig c = SmallConfig();
    c.target_update_interval = interval;
    Sac sac(c, rng);
    const Batch batch = RandomBatch(c, rng);
    for (int u = 1; u <= 6; ++u) {
      const Eigen::VectorXf before = sac.impl().target[1].params();
      sac.Update(batch, rng);
      const bool moved = sac.impl().target[1].params() != before;
      EXPECT_EQ(moved, u % interval == 0) << "interval " << interval << " update " << u;
    }
  }
}

TEST(SacTest, AutoEntropyMovesLogAlphaByOneAdamStep) {
  Rng rng(14);
  SacConfig c = SmallConfig();
  c.auto_entropy = true;
  c.target_entropy = 5.0f;  // far above the policy's entropy: alpha must grow
  Sac sac(c, rng);
  const Batch batch = RandomBatch(c, rng);
  const float before = std::log(sac.alpha());
  const SacUpdateStats st = sac.Update(batch, rng);
  // First Adam step: log_alpha moves by lr in the direction of -gradient, gradient =
  // -(mean log pi + target_entropy) = entropy - 5 < 0.
  EXPECT_LT(st.entropy, 5.0f);
  EXPECT_NEAR(std::log(sac.alpha()), before + c.alpha_lr, 1e-6);
  EXPECT_FLOAT_EQ(st.alpha, c.alpha);
  EXPECT_NEAR(st.alpha_loss, -before * (-st.entropy + 5.0f), 1e-5);
}

TEST(SacTest, FixedAlphaStaysFixed) {
  Rng rng(15);
  Sac sac(SmallConfig(), rng);
  const Batch batch = RandomBatch(SmallConfig(), rng);
  sac.Update(batch, rng);
  EXPECT_FLOAT_EQ(sac.alpha(), 0.2f);
}

// Weights and stats after a few updates, for the determinism tests.
struct Trace {
  std::vector<float> stats;
  Eigen::VectorXf policy, critic0, target1;
};

Trace RunUpdates(int threads, uint64_t seed, int updates) {
  Rng init(seed);
  SacConfig c = SmallConfig();
  c.threads = threads;
  c.auto_entropy = true;
  Sac sac(c, init);
  Rng data(seed + 1), noise(seed + 2);
  Trace t;
  QuadraticExtra extra(0.5);
  for (int u = 0; u < updates; ++u) {
    const Batch batch = RandomBatch(c, data, c.action_dim);
    const SacUpdateStats s = sac.Update(batch, noise, &extra);
    t.stats.insert(t.stats.end(), {s.critic_loss, s.actor_loss, s.alpha, s.entropy, s.mean_q});
  }
  t.policy = sac.impl().policy.params();
  t.critic0 = sac.impl().critic[0].params();
  t.target1 = sac.impl().target[1].params();
  return t;
}

TEST(SacTest, SameSeedGivesBitIdenticalUpdatesWithOneOrTwoThreads) {
  const Trace a = RunUpdates(1, 21, 5), b = RunUpdates(1, 21, 5), c = RunUpdates(2, 21, 5),
              d = RunUpdates(1, 22, 5);
  EXPECT_EQ(a.stats, b.stats);
  EXPECT_EQ(a.policy, b.policy);
  EXPECT_EQ(a.stats, c.stats);
  EXPECT_EQ(a.policy, c.policy);
  EXPECT_EQ(a.critic0, c.critic0);
  EXPECT_EQ(a.target1, c.target1);
  EXPECT_NE(a.policy, d.policy);
}

TEST(SacTest, ActIsInTheBoxAndDeterministicActIsRepeatable) {
  Rng rng(16);
  SacConfig c = SmallConfig();
  Sac sac(c, rng);
  Eigen::VectorXf obs = Eigen::VectorXf::Constant(3, 0.5f), goal = Eigen::VectorXf::Ones(2);
  Eigen::VectorXf a1(2), a2(2);
  sac.Act(obs, goal, true, rng, a1);
  sac.Act(obs, goal, true, rng, a2);
  EXPECT_EQ(a1, a2);
  for (int k = 0; k < 50; ++k) {
    sac.Act(obs, goal, false, rng, a2);
    EXPECT_GE(a2[0], -1.0f);
    EXPECT_LE(a2[0], 1.0f);
    EXPECT_GE(a2[1], 0.0f);
    EXPECT_LE(a2[1], 4.0f);
  }
  // The batch-1 action equals the batched sample with the same noise.
  auto& m = sac.impl();
  Rng n1(5), n2(5);
  sac.Act(obs, goal, false, n1, a1);
  m.sample_cur.work.input().col(0) << obs, goal;
  for (int i = 0; i < 2; ++i) m.sample_cur.eps(i, 0) = static_cast<float>(n2.Normal());
  detail::SampleForward(m.policy, m.shape, m.sample_cur, 1);
  EXPECT_LT((a1 - m.sample_cur.action.col(0)).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(SacTest, BadConfigAndBadSizesAreRefusedWithClearMessages) {
  Rng rng(17);
  SacConfig c = SmallConfig();
  c.obs_dim = 0;
  try {
    Sac sac(c, rng);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "error: SacConfig.obs_dim: must be >= 1, got 0");
  }
  c = SmallConfig();
  c.action_high[1] = -1.0f;
  EXPECT_THROW(Sac(c, rng), Error);
  c = SmallConfig();
  Sac sac(c, rng);
  Eigen::VectorXf obs(4), goal(2), action(2);
  try {
    sac.Act(obs, goal, true, rng, action);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "error: Sac::Act obs: has 4 entries, expected 3");
  }
  Batch wrong(3, 2, 2, 0, 5);
  try {
    sac.Update(wrong, rng);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "error: Batch.obs: is 3 x 5, expected 3 x 6");
  }
}

// ---- Checkpoints --------------------------------------------------------------------------

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("brhpo_sac_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(SacCheckpointTest, RoundTripGivesIdenticalOutputsAndIdenticalNextUpdates) {
  Rng rng(31);
  SacConfig c = SmallConfig();
  c.auto_entropy = true;
  Sac a(c, rng);
  Rng data(32), noise(33);
  for (int u = 0; u < 3; ++u) a.Update(RandomBatch(c, data), noise);
  const std::string path = TempPath("roundtrip.ckpt");
  Checkpoint ck;
  a.Save(&ck);
  ck.Put("trainer/rng", noise.SaveState());
  ck.Save(path);

  Rng other(99);
  Sac b(c, other);  // different initial weights
  const Checkpoint loaded = Checkpoint::Load(path);
  b.Load(loaded);
  Rng noise_b(0);
  noise_b.RestoreState(loaded.Get("trainer/rng"));
  EXPECT_EQ(b.update_count(), 3);
  EXPECT_EQ(b.alpha(), a.alpha());
  Eigen::VectorXf obs = Eigen::VectorXf::Constant(3, 0.2f), goal = Eigen::VectorXf::Ones(2);
  Eigen::VectorXf aa(2), ab(2);
  a.Act(obs, goal, true, rng, aa);
  b.Act(obs, goal, true, rng, ab);
  EXPECT_EQ(aa, ab);
  EXPECT_EQ(a.QValue(obs, goal, aa), b.QValue(obs, goal, ab));
  // Subsequent updates are bit-identical.
  for (int u = 0; u < 3; ++u) {
    Rng d1(40 + u), d2(40 + u);
    const SacUpdateStats sa = a.Update(RandomBatch(c, d1), noise);
    const SacUpdateStats sb = b.Update(RandomBatch(c, d2), noise_b);
    EXPECT_EQ(sa.critic_loss, sb.critic_loss);
    EXPECT_EQ(sa.actor_loss, sb.actor_loss);
    EXPECT_EQ(sa.alpha, sb.alpha);
  }
  EXPECT_EQ(a.impl().policy.params(), b.impl().policy.params());
  EXPECT_EQ(a.impl().target[0].params(), b.impl().target[0].params());
  EXPECT_EQ(a.impl().critic_adam[1].v(), b.impl().critic_adam[1].v());
  std::filesystem::remove(path);
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SacCheckpointTest, TruncatedCorruptedAndForeignFilesAreRefused) {
  Rng rng(34);
  Sac a(SmallConfig(), rng);
  Checkpoint ck;
  a.Save(&ck);
  const std::string path = TempPath("bad.ckpt");
  ck.Save(path);
  const std::string good = [&] {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  auto write = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  };
  const uint64_t payload = good.size() - 24 - 8;

  write(good.substr(0, good.size() - 100));
  EXPECT_EQ(Message([&] { Checkpoint::Load(path); }),
            path + ": error: truncated file: header says " + std::to_string(payload) +
                " payload bytes, file holds " + std::to_string(payload - 100));
  write(good.substr(0, 10));
  EXPECT_EQ(Message([&] { Checkpoint::Load(path); }),
            path + ": error: truncated file: 10 bytes, shorter than the 24-byte header");
  std::string corrupt = good;
  corrupt[good.size() / 2] ^= 0x10;
  write(corrupt);
  EXPECT_EQ(Message([&] { Checkpoint::Load(path); }),
            path + ": error: checksum mismatch (file is corrupted)");
  write("PNG\x89 not a checkpoint at all, but long enough");
  EXPECT_EQ(Message([&] { Checkpoint::Load(path); }),
            path + ": error: not a brhpo checkpoint (bad magic)");
  std::string future = good;
  future[8] = 7;
  write(future);
  EXPECT_EQ(Message([&] { Checkpoint::Load(path); }),
            path + ": error: unsupported checkpoint version 7 (this build reads version 1)");
  EXPECT_EQ(Message([&] { Checkpoint::Load(path + ".missing"); }),
            path + ".missing: error: cannot open file");

  // A valid file for a different agent: refused before anything changes.
  write(good);
  SacConfig other = SmallConfig();
  other.obs_dim = 4;
  Rng rng2(35);
  Sac b(other, rng2);
  const Eigen::VectorXf before = b.impl().policy.params();
  const Checkpoint loaded = Checkpoint::Load(path);
  EXPECT_EQ(Message([&] { b.Load(loaded); }),
            path + ": error: sac/config: obs_dim is 3 in the file, 4 in this agent");
  SacConfig wider = SmallConfig();
  wider.hidden = {8, 9};
  Sac w(wider, rng2);
  EXPECT_EQ(Message([&] { w.Load(loaded); }),
            path + ": error: sac/config: hidden[1] is 7 in the file, 9 in this agent");
  EXPECT_EQ(Message([&] { a.Load(loaded, "high"); }),
            path + ": error: high/config: missing section");
  EXPECT_EQ(b.impl().policy.params(), before);

  // A damaged section (valid checksum, wrong length) is refused without changing the agent.
  Checkpoint damaged = loaded;
  std::string state = damaged.Get("sac/critic2");
  state.resize(state.size() - 4);
  damaged.Put("sac/critic2", state);
  damaged.Save(path);
  Rng rng3(36);
  Sac c(SmallConfig(), rng3);
  const Eigen::VectorXf c_before = c.impl().policy.params();
  EXPECT_EQ(Message([&] { c.Load(Checkpoint::Load(path)); }),
            path + ": error: sac/critic2: section too short: float array needs " +
                std::to_string(c.impl().critic[1].num_params() * 4) + " bytes at offset " +
                std::to_string(8 + c.impl().critic[1].num_params() * 8 + 8) + ", " +
                std::to_string(c.impl().critic[1].num_params() * 4 - 4) + " left");
  EXPECT_EQ(c.impl().policy.params(), c_before);
  std::filesystem::remove(path);
}

// An untrusted file's size claims are checked against the file's real length and against the
// agent's own sizes before anything is allocated from them: a header that claims 2^40 payload
// bytes, a network layer of 10^9 units and a replay buffer of 10^12 transitions are refused,
// and the process's peak memory does not grow.
long PeakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

TEST(SacCheckpointTest, HugeSizeClaimsAreRefusedBeforeAnythingIsAllocated) {
  Rng rng(37);
  Sac a(SmallConfig(), rng);
  ReplayBuffer replay(64, 3, 2, 2, 0);
  Checkpoint ck;
  a.Save(&ck);
  replay.Save(&ck, "replay");
  const std::string path = TempPath("huge.ckpt");
  ck.Save(path);
  const long rss_before = PeakRssKb();

  // The header's payload size.
  std::string bytes = [&] {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const uint64_t payload = bytes.size() - 24 - 8;
  const uint64_t claim = 1ULL << 40;
  std::memcpy(bytes.data() + 16, &claim, 8);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_EQ(Message([&] { Checkpoint::Load(path); }),
            path + ": error: truncated file: header says 1099511627776 payload bytes, file holds " +
                std::to_string(payload));

  // A layer of 10^9 units in the network's config section (a valid file otherwise).
  Checkpoint huge = ck;
  std::string config = huge.Get("sac/config");
  const uint64_t units = 1000000000ULL;
  std::memcpy(config.data() + 4 * 8, &units, 8);  // obs, goal, action, layers, hidden[0]
  huge.Put("sac/config", config);
  huge.Save(path);
  Rng rng2(38);
  Sac b(SmallConfig(), rng2);
  EXPECT_EQ(Message([&] { b.Load(Checkpoint::Load(path)); }),
            path + ": error: sac/config: hidden[0] is 1000000000 in the file, 8 in this agent");

  // A replay buffer of 10^12 transitions.
  Checkpoint big = ck;
  std::string rb = big.Get("replay");
  const uint64_t capacity = 1000000000000ULL;
  std::memcpy(rb.data(), &capacity, 8);
  big.Put("replay", rb);
  big.Save(path);
  ReplayBuffer other(64, 3, 2, 2, 0);
  EXPECT_EQ(Message([&] { other.Load(Checkpoint::Load(path), "replay"); }),
            path + ": error: replay: capacity is 1000000000000 in the file, 64 in this buffer");
  EXPECT_LT(PeakRssKb() - rss_before, 64 * 1024) << "peak memory grew by more than 64 MiB";
  std::filesystem::remove(path);
}

TEST(SacCheckpointFileTest, SectionsRoundTripAndSaveIsAtomic) {
  const std::string path = TempPath("sections.ckpt");
  Checkpoint ck;
  SectionWriter w;
  w.U32(7);
  w.I64(-5);
  w.F64(0.25);
  w.String("hello");
  Eigen::MatrixXf m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  w.Matrix(m);
  ck.Put("trainer/counters", w.Take());
  ck.Put("empty", "");
  ck.Save(path);
  // No temporary file is left behind.
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    EXPECT_EQ(e.path().string().find(path + ".tmp"), std::string::npos);
  }
  const Checkpoint back = Checkpoint::Load(path);
  EXPECT_EQ(back.SectionNames(), (std::vector<std::string>{"empty", "trainer/counters"}));
  SectionReader r(back, "trainer/counters");
  EXPECT_EQ(r.U32(), 7u);
  EXPECT_EQ(r.I64(), -5);
  EXPECT_EQ(r.F64(), 0.25);
  EXPECT_EQ(r.String(), "hello");
  Eigen::MatrixXf m2;
  EXPECT_EQ(Message([&] {
              SectionReader(back, "trainer/counters").U32(), r.MatrixInto(&m2, 3, 2, "weights");
            }),
            path + ": error: trainer/counters: weights is 2 x 3 in the file, expected 3 x 2");
  SectionReader r2(back, "trainer/counters");
  r2.U32();
  r2.I64();
  r2.F64();
  r2.String();
  r2.MatrixInto(&m2, 2, 3, "weights");
  EXPECT_EQ(m2, m);
  r2.Finish();
  SectionReader r3(back, "trainer/counters");
  r3.U32();
  EXPECT_EQ(Message([&] { r3.Finish(); }),
            path + ": error: trainer/counters: " + std::to_string(r3.remaining()) +
                " unexpected bytes at the end of the section");
  std::filesystem::remove(path);
}

// ---- Replay buffer ------------------------------------------------------------------------

TEST(SacReplayBufferTest, RingOverwritesOldestAndSamplesUniformly) {
  ReplayBuffer buf(4, 1, 1, 1, 1);
  Eigen::VectorXf v(1), e(1);
  for (int i = 0; i < 6; ++i) {
    v[0] = static_cast<float>(i);
    e[0] = 10.0f * i;
    buf.Add(v, v, v, static_cast<float>(i), v, v, 1.0f, e);
  }
  EXPECT_EQ(buf.size(), 4);
  Batch batch = buf.MakeBatch(4000);
  Rng rng(41);
  buf.Sample(rng, &batch);
  int counts[6] = {};
  for (int b = 0; b < batch.size(); ++b) {
    const int i = static_cast<int>(batch.obs(0, b));
    ++counts[i];
    EXPECT_EQ(batch.reward[b], static_cast<float>(i));
    EXPECT_EQ(batch.extra(0, b), 10.0f * i);
  }
  EXPECT_EQ(counts[0] + counts[1], 0);  // overwritten
  for (int i = 2; i < 6; ++i) EXPECT_NEAR(counts[i], 1000, 120) << i;
  // Same RNG state, same batch.
  Rng r1(7), r2(7);
  Batch b1 = buf.MakeBatch(16), b2 = buf.MakeBatch(16);
  buf.Sample(r1, &b1);
  buf.Sample(r2, &b2);
  EXPECT_EQ(b1.obs, b2.obs);
}

TEST(SacReplayBufferTest, SaveLoadRoundTripAndMismatchRefused) {
  ReplayBuffer buf(5, 2, 1, 1);
  Eigen::VectorXf o(2), g(1), a(1);
  for (int i = 0; i < 3; ++i) {
    o << i, -i;
    g << 0.5f * i;
    a << 0.1f * i;
    buf.Add(o, g, a, -1.0f * i, o, g, i == 2 ? 0.0f : 1.0f);
  }
  Checkpoint ck;
  buf.Save(&ck, "low/replay");
  const std::string path = TempPath("replay.ckpt");
  ck.Save(path);
  const Checkpoint back = Checkpoint::Load(path);
  ReplayBuffer copy(5, 2, 1, 1);
  copy.Load(back, "low/replay");
  EXPECT_EQ(copy.size(), 3);
  Rng r1(3), r2(3);
  Batch b1 = buf.MakeBatch(8), b2 = copy.MakeBatch(8);
  buf.Sample(r1, &b1);
  copy.Sample(r2, &b2);
  EXPECT_EQ(b1.obs, b2.obs);
  EXPECT_EQ(b1.mask, b2.mask);
  EXPECT_EQ(b1.reward, b2.reward);
  ReplayBuffer other(5, 3, 1, 1);
  EXPECT_EQ(Message([&] { other.Load(back, "low/replay"); }),
            path + ": error: low/replay: obs_dim is 2 in the file, 3 in this buffer");
  EXPECT_EQ(other.size(), 0);
  std::filesystem::remove(path);
}

TEST(SacReplayBufferTest, BadInputIsRefused) {
  EXPECT_EQ(Message([] { ReplayBuffer(0, 1, 1, 1); }),
            "error: ReplayBuffer capacity: must be >= 1, got 0");
  ReplayBuffer buf(3, 2, 0, 1);
  Batch batch = buf.MakeBatch(2);
  Rng rng(1);
  EXPECT_EQ(Message([&] { buf.Sample(rng, &batch); }),
            "error: ReplayBuffer::Sample: the buffer is empty");
  Eigen::VectorXf o(3), a(1), none(0);
  EXPECT_EQ(Message([&] { buf.Add(o, none, a, 0, o, none, 1); }),
            "error: ReplayBuffer::Add obs: has 3 entries, expected 2");
}

}  // namespace
}  // namespace brhpo
