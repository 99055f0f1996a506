// Sac::Save / Sac::Load: the agent's sections of a Checkpoint (see sac.h for the list).
#include <cmath>

#include "agent/sac/detail_sac.h"
#include "agent/sac/sac.h"
#include "common/error.h"

namespace brhpo {

namespace {

void WriteNet(const detail::Mlp& net, const detail::Adam* adam, SectionWriter* w) {
  w->U64(net.num_params());
  w->Floats(net.params().data(), net.num_params());
  if (adam != nullptr) {
    w->I64(adam->step());
    w->Floats(adam->m().data(), adam->size());
    w->Floats(adam->v().data(), adam->size());
  }
}

// A network (and its optimizer) read into staging copies; applied only once all sections
// have been read without error.
struct StagedNet {
  Eigen::VectorXf params, m, v;
  int64_t step = 0;
};

StagedNet ReadNet(const Checkpoint& ckpt, const std::string& section, int64_t num_params,
                  bool with_adam) {
  SectionReader r(ckpt, section);
  const uint64_t n = r.U64();
  if (static_cast<int64_t>(n) != num_params) {
    r.Fail("holds " + std::to_string(n) + " parameters, this agent's network has " +
           std::to_string(num_params) + " (different layer sizes)");
  }
  StagedNet s;
  s.params.resize(num_params);
  r.Floats(s.params.data(), num_params);
  if (with_adam) {
    s.step = r.I64();
    if (s.step < 0) r.Fail("negative Adam step count " + std::to_string(s.step));
    s.m.resize(num_params);
    s.v.resize(num_params);
    r.Floats(s.m.data(), num_params);
    r.Floats(s.v.data(), num_params);
  }
  r.Finish();
  return s;
}

void Apply(const StagedNet& s, detail::Mlp* net, detail::Adam* adam) {
  net->params() = s.params;
  if (adam != nullptr) {
    adam->m() = s.m;
    adam->v() = s.v;
    adam->set_step(s.step);
  }
}

}  // namespace

void Sac::Save(Checkpoint* checkpoint, const std::string& prefix) const {
  const detail::SacImpl& m = *impl_;
  {
    SectionWriter w;
    w.U64(m.config.obs_dim);
    w.U64(m.config.goal_dim);
    w.U64(m.config.action_dim);
    w.U64(m.config.hidden.size());
    for (int h : m.config.hidden) w.U64(h);
    checkpoint->Put(prefix + "/config", w.Take());
  }
  const char* names[2][2] = {{"/critic1", "/critic2"}, {"/target1", "/target2"}};
  {
    SectionWriter w;
    WriteNet(m.policy, &m.policy_adam, &w);
    checkpoint->Put(prefix + "/policy", w.Take());
  }
  for (int j = 0; j < 2; ++j) {
    SectionWriter c, t;
    WriteNet(m.critic[j], &m.critic_adam[j], &c);
    WriteNet(m.target[j], nullptr, &t);
    checkpoint->Put(prefix + names[0][j], c.Take());
    checkpoint->Put(prefix + names[1][j], t.Take());
  }
  {
    SectionWriter w;
    w.F32(m.log_alpha);
    w.I64(m.alpha_adam.step());
    w.F32(m.alpha_adam.m()[0]);
    w.F32(m.alpha_adam.v()[0]);
    w.I64(m.updates);
    checkpoint->Put(prefix + "/state", w.Take());
  }
}

void Sac::Load(const Checkpoint& checkpoint, const std::string& prefix) {
  detail::SacImpl& m = *impl_;
  // Structure must match this agent exactly.
  {
    SectionReader r(checkpoint, prefix + "/config");
    auto expect = [&](const std::string& field, int64_t mine) {
      const uint64_t stored = r.U64();
      if (static_cast<int64_t>(stored) != mine) {
        r.Fail(field + " is " + std::to_string(stored) + " in the file, " + std::to_string(mine) +
               " in this agent");
      }
    };
    expect("obs_dim", m.config.obs_dim);
    expect("goal_dim", m.config.goal_dim);
    expect("action_dim", m.config.action_dim);
    expect("number of hidden layers", static_cast<int64_t>(m.config.hidden.size()));
    for (size_t i = 0; i < m.config.hidden.size(); ++i) {
      expect("hidden[" + std::to_string(i) + "]", m.config.hidden[i]);
    }
    r.Finish();
  }
  // Read every section into staging copies first: nothing changes unless all of them are valid.
  const StagedNet policy = ReadNet(checkpoint, prefix + "/policy", m.policy.num_params(), true);
  const StagedNet c1 = ReadNet(checkpoint, prefix + "/critic1", m.critic[0].num_params(), true);
  const StagedNet c2 = ReadNet(checkpoint, prefix + "/critic2", m.critic[1].num_params(), true);
  const StagedNet t1 = ReadNet(checkpoint, prefix + "/target1", m.target[0].num_params(), false);
  const StagedNet t2 = ReadNet(checkpoint, prefix + "/target2", m.target[1].num_params(), false);
  SectionReader r(checkpoint, prefix + "/state");
  const float log_alpha = r.F32();
  const int64_t alpha_step = r.I64();
  const float alpha_m = r.F32();
  const float alpha_v = r.F32();
  const int64_t updates = r.I64();
  r.Finish();
  if (!std::isfinite(log_alpha)) r.Fail("log alpha is not finite");
  if (alpha_step < 0 || updates < 0) r.Fail("negative step counter");

  Apply(policy, &m.policy, &m.policy_adam);
  Apply(c1, &m.critic[0], &m.critic_adam[0]);
  Apply(c2, &m.critic[1], &m.critic_adam[1]);
  Apply(t1, &m.target[0], nullptr);
  Apply(t2, &m.target[1], nullptr);
  m.log_alpha = log_alpha;
  m.alpha_adam.set_step(alpha_step);
  m.alpha_adam.m()[0] = alpha_m;
  m.alpha_adam.v()[0] = alpha_v;
  m.updates = updates;
}

}  // namespace brhpo
