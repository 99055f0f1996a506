// ObsNormalizer: running per-dimension statistics of the observations an agent has seen, and
// the map the networks' observation inputs go through when an agent normalizes them:
//   x -> clip((x - mean) / std, -clip, clip),   std = sqrt(max(E[x^2] - mean^2, min_std^2)),
// as HER's normalizer (Andrychowicz et al. 2017: clip 5, a floor of 0.01 on the std). Before
// the first Observe the map is the identity. Only the observation part of a network's input
// goes through it: goals and subgoals stay in their task units (they are positions).
//
// Why (agent/brhpo/README.md, "Reacher3D"): the arm's observation carries joint velocities of
// 10-70 rad/s and two unlimited roll angles that wind up to +-50 rad, against O(1) positions;
// its critics overestimated from the first 10,000 steps and diverged.
//
//   ObsNormalizer norm(obs_dim);
//   norm.Observe(obs);                 // every training observation
//   norm.ApplyInPlace(batch.obs);      // a sampled batch (column per sample), before Update
//   norm.Apply(obs, scratch);          // one observation, before Act
//
// Observe and Apply allocate nothing. The sums are double, so that millions of observations
// keep their precision; the map's mean and scale are float, refreshed by every Observe.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "agent/sac/checkpoint.h"

namespace brhpo {

class ObsNormalizer {
 public:
  static constexpr float kDefaultClip = 5.0f;
  static constexpr float kDefaultMinStd = 0.01f;

  // dim >= 1, clip > 0, min_std > 0 (brhpo::Error otherwise).
  explicit ObsNormalizer(int dim, float clip = kDefaultClip, float min_std = kDefaultMinStd);

  // Adds one observation (dim) to the statistics. A non-finite entry is refused with
  // brhpo::Error (environments never return one).
  void Observe(const Eigen::Ref<const Eigen::VectorXf>& x);

  // out = the normalized x (both dim).
  void Apply(const Eigen::Ref<const Eigen::VectorXf>& x, Eigen::Ref<Eigen::VectorXf> out) const;
  // Every column of m (dim rows) normalized in place.
  void ApplyInPlace(Eigen::Ref<Eigen::MatrixXf> m) const;

  int dim() const { return static_cast<int>(sum_.size()); }
  int64_t count() const { return count_; }
  const Eigen::VectorXf& mean() const { return mean_; }
  const Eigen::VectorXf& std() const { return std_; }

  // One checkpoint section: dim, clip, min_std, count, the sums. Load checks dim, clip and
  // min_std against this normalizer and the section's length, and the sums for sense (finite,
  // sum of squares >= 0), before changing anything; brhpo::Error names file and section.
  void Save(Checkpoint* checkpoint, const std::string& section) const;
  void Load(const Checkpoint& checkpoint, const std::string& section);

 private:
  void Refresh();

  float clip_;
  float min_std_;
  int64_t count_ = 0;
  Eigen::VectorXd sum_;     // sum of x
  Eigen::VectorXd sum_sq_;  // sum of x^2
  Eigen::VectorXf mean_;    // 0 before the first Observe
  Eigen::VectorXf std_;     // 1 before the first Observe
  Eigen::VectorXf inv_std_;
};

}  // namespace brhpo
