// Replay buffer: a preallocated ring of transitions with uniform sampling.
//
// All storage (one column per slot) is allocated by the constructor; Add and Sample allocate
// nothing. When full, Add overwrites the oldest transition. Sample draws batch_size indices
// uniformly with replacement from the stored transitions using the caller's Rng (the run's
// own seeded generator; the buffer never owns or reseeds one), so the same Rng state gives the
// same batch.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "agent/sac/batch.h"
#include "agent/sac/checkpoint.h"
#include "common/rng.h"

namespace brhpo {

class ReplayBuffer {
 public:
  // capacity >= 1; obs_dim, action_dim >= 1; goal_dim, extra_dim >= 0. Throws brhpo::Error
  // on a bad size.
  ReplayBuffer(int64_t capacity, int obs_dim, int goal_dim, int action_dim, int extra_dim = 0);

  // Stores one transition (env units). Vector lengths must match the dims (checked with an
  // error). mask: 0 only for a real termination, 1 otherwise (truncation bootstraps).
  // extra may be empty when extra_dim is 0.
  void Add(const Eigen::Ref<const Eigen::VectorXf>& obs,
           const Eigen::Ref<const Eigen::VectorXf>& goal,
           const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
           const Eigen::Ref<const Eigen::VectorXf>& next_obs,
           const Eigen::Ref<const Eigen::VectorXf>& next_goal, float mask,
           const Eigen::Ref<const Eigen::VectorXf>& extra = Eigen::VectorXf());

  // Fills *batch (which must have been constructed with this buffer's dims; its column count
  // is the batch size) with uniform draws with replacement. Throws brhpo::Error if the buffer
  // is empty or the batch has the wrong dims. Allocates nothing.
  void Sample(Rng& rng, Batch* batch) const;
  // A batch with this buffer's dims, sized for batch_size samples (allocates; call once).
  Batch MakeBatch(int batch_size) const;

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  int goal_dim() const { return goal_dim_; }
  int action_dim() const { return action_dim_; }
  int extra_dim() const { return extra_dim_; }

  // Stores the contents (only the filled part) in section `section`; Load checks the dims and
  // capacity against this buffer before it changes anything and throws brhpo::Error naming the
  // file, the section and the field that differs.
  void Save(Checkpoint* checkpoint, const std::string& section = "replay") const;
  void Load(const Checkpoint& checkpoint, const std::string& section = "replay");

 private:
  int64_t capacity_;
  int obs_dim_, goal_dim_, action_dim_, extra_dim_;
  int64_t size_ = 0;           // transitions stored (<= capacity)
  int64_t next_ = 0;           // slot the next Add writes
  Eigen::MatrixXf obs_;        // (obs_dim x capacity)
  Eigen::MatrixXf goal_;       // (goal_dim x capacity)
  Eigen::MatrixXf action_;     // (action_dim x capacity), env units
  Eigen::RowVectorXf reward_;  // (capacity)
  Eigen::MatrixXf next_obs_;   // (obs_dim x capacity)
  Eigen::MatrixXf next_goal_;  // (goal_dim x capacity)
  Eigen::RowVectorXf mask_;    // (capacity)
  Eigen::MatrixXf extra_;      // (extra_dim x capacity)
};

}  // namespace brhpo
