#include "agent/sac/replay_buffer.h"

#include "common/error.h"

namespace brhpo {

namespace {
void CheckLength(const char* what, int64_t got, int64_t want) {
  if (got != want) {
    throw Error(Location{"", 0, 0, std::string("ReplayBuffer::Add ") + what},
                "has " + std::to_string(got) + " entries, expected " + std::to_string(want));
  }
}
}  // namespace

ReplayBuffer::ReplayBuffer(int64_t capacity, int obs_dim, int goal_dim, int action_dim,
                           int extra_dim)
    : capacity_(capacity),
      obs_dim_(obs_dim),
      goal_dim_(goal_dim),
      action_dim_(action_dim),
      extra_dim_(extra_dim) {
  auto bad = [](const char* field, const std::string& message) {
    throw Error(Location{"", 0, 0, std::string("ReplayBuffer ") + field}, message);
  };
  if (capacity < 1) bad("capacity", "must be >= 1, got " + std::to_string(capacity));
  if (obs_dim < 1) bad("obs_dim", "must be >= 1, got " + std::to_string(obs_dim));
  if (goal_dim < 0) bad("goal_dim", "must be >= 0, got " + std::to_string(goal_dim));
  if (action_dim < 1) bad("action_dim", "must be >= 1, got " + std::to_string(action_dim));
  if (extra_dim < 0) bad("extra_dim", "must be >= 0, got " + std::to_string(extra_dim));
  obs_ = Eigen::MatrixXf::Zero(obs_dim, capacity);
  goal_ = Eigen::MatrixXf::Zero(goal_dim, capacity);
  action_ = Eigen::MatrixXf::Zero(action_dim, capacity);
  reward_ = Eigen::RowVectorXf::Zero(capacity);
  next_obs_ = Eigen::MatrixXf::Zero(obs_dim, capacity);
  next_goal_ = Eigen::MatrixXf::Zero(goal_dim, capacity);
  mask_ = Eigen::RowVectorXf::Zero(capacity);
  extra_ = Eigen::MatrixXf::Zero(extra_dim, capacity);
}

void ReplayBuffer::Add(const Eigen::Ref<const Eigen::VectorXf>& obs,
                       const Eigen::Ref<const Eigen::VectorXf>& goal,
                       const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
                       const Eigen::Ref<const Eigen::VectorXf>& next_obs,
                       const Eigen::Ref<const Eigen::VectorXf>& next_goal, float mask,
                       const Eigen::Ref<const Eigen::VectorXf>& extra) {
  CheckLength("obs", obs.size(), obs_dim_);
  CheckLength("goal", goal.size(), goal_dim_);
  CheckLength("action", action.size(), action_dim_);
  CheckLength("next_obs", next_obs.size(), obs_dim_);
  CheckLength("next_goal", next_goal.size(), goal_dim_);
  CheckLength("extra", extra.size(), extra_dim_);
  const int64_t i = next_;
  obs_.col(i) = obs;
  goal_.col(i) = goal;
  action_.col(i) = action;
  reward_[i] = reward;
  next_obs_.col(i) = next_obs;
  next_goal_.col(i) = next_goal;
  mask_[i] = mask;
  extra_.col(i) = extra;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

Batch ReplayBuffer::MakeBatch(int batch_size) const {
  return Batch(obs_dim_, goal_dim_, action_dim_, extra_dim_, batch_size);
}

void ReplayBuffer::Sample(Rng& rng, Batch* batch) const {
  if (size_ == 0) throw Error("ReplayBuffer::Sample: the buffer is empty");
  if (batch->obs.rows() != obs_dim_ || batch->goal.rows() != goal_dim_ ||
      batch->action.rows() != action_dim_ || batch->extra.rows() != extra_dim_ ||
      batch->next_obs.rows() != obs_dim_ || batch->next_goal.rows() != goal_dim_) {
    throw Error("ReplayBuffer::Sample: the batch's dims differ from the buffer's");
  }
  const int n = batch->size();
  for (int b = 0; b < n; ++b) {
    const auto i = static_cast<int64_t>(rng.UniformInt(static_cast<uint64_t>(size_)));
    batch->obs.col(b) = obs_.col(i);
    batch->goal.col(b) = goal_.col(i);
    batch->action.col(b) = action_.col(i);
    batch->reward[b] = reward_[i];
    batch->next_obs.col(b) = next_obs_.col(i);
    batch->next_goal.col(b) = next_goal_.col(i);
    batch->mask[b] = mask_[i];
    batch->extra.col(b) = extra_.col(i);
  }
}

void ReplayBuffer::Save(Checkpoint* checkpoint, const std::string& section) const {
  SectionWriter w;
  w.U64(capacity_);
  w.U64(obs_dim_);
  w.U64(goal_dim_);
  w.U64(action_dim_);
  w.U64(extra_dim_);
  w.U64(size_);
  w.U64(next_);
  const int64_t n = size_;
  w.Floats(obs_.data(), obs_dim_ * n);
  w.Floats(goal_.data(), goal_dim_ * n);
  w.Floats(action_.data(), action_dim_ * n);
  w.Floats(reward_.data(), n);
  w.Floats(next_obs_.data(), obs_dim_ * n);
  w.Floats(next_goal_.data(), goal_dim_ * n);
  w.Floats(mask_.data(), n);
  w.Floats(extra_.data(), extra_dim_ * n);
  checkpoint->Put(section, w.Take());
}

void ReplayBuffer::Load(const Checkpoint& checkpoint, const std::string& section) {
  SectionReader r(checkpoint, section);
  auto expect = [&](const char* field, int64_t mine) {
    const uint64_t stored = r.U64();
    if (static_cast<int64_t>(stored) != mine) {
      r.Fail(std::string(field) + " is " + std::to_string(stored) + " in the file, " +
             std::to_string(mine) + " in this buffer");
    }
  };
  expect("capacity", capacity_);
  expect("obs_dim", obs_dim_);
  expect("goal_dim", goal_dim_);
  expect("action_dim", action_dim_);
  expect("extra_dim", extra_dim_);
  const auto size = static_cast<int64_t>(r.U64());
  const auto next = static_cast<int64_t>(r.U64());
  if (size < 0 || size > capacity_) r.Fail("size " + std::to_string(size) + " exceeds capacity");
  if (next < 0 || next >= capacity_ || (size < capacity_ && next != size)) {
    r.Fail("write position " + std::to_string(next) + " is inconsistent with size " +
           std::to_string(size));
  }
  const int64_t floats_per = 2 * obs_dim_ + 2 * goal_dim_ + action_dim_ + 2 + extra_dim_;
  const uint64_t want = static_cast<uint64_t>(floats_per * size) * sizeof(float);
  if (r.remaining() != want) {
    r.Fail("holds " + std::to_string(r.remaining()) + " data bytes, " + std::to_string(want) +
           " expected for " + std::to_string(size) + " transitions");
  }
  // The length is right, so the reads below cannot fail half-way.
  r.Floats(obs_.data(), obs_dim_ * size);
  r.Floats(goal_.data(), goal_dim_ * size);
  r.Floats(action_.data(), action_dim_ * size);
  r.Floats(reward_.data(), size);
  r.Floats(next_obs_.data(), obs_dim_ * size);
  r.Floats(next_goal_.data(), goal_dim_ * size);
  r.Floats(mask_.data(), size);
  r.Floats(extra_.data(), extra_dim_ * size);
  r.Finish();
  size_ = size;
  next_ = next;
}

}  // namespace brhpo
