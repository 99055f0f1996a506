#include "agent/sac/obs_normalizer.h"

#include <cmath>

#include "common/error.h"

namespace brhpo {

ObsNormalizer::ObsNormalizer(int dim, float clip, float min_std) : clip_(clip), min_std_(min_std) {
  if (dim < 1) throw Error("ObsNormalizer: dim must be >= 1, got " + std::to_string(dim));
  if (!(clip > 0.0f) || !std::isfinite(clip)) {
    throw Error("ObsNormalizer: clip must be a positive number");
  }
  if (!(min_std > 0.0f) || !std::isfinite(min_std)) {
    throw Error("ObsNormalizer: min_std must be a positive number");
  }
  sum_.setZero(dim);
  sum_sq_.setZero(dim);
  mean_.setZero(dim);
  std_.setOnes(dim);
  inv_std_.setOnes(dim);
}

void ObsNormalizer::Observe(const Eigen::Ref<const Eigen::VectorXf>& x) {
  if (x.size() != sum_.size()) {
    throw Error("ObsNormalizer::Observe: observation has " + std::to_string(x.size()) +
                " entries, expected " + std::to_string(sum_.size()));
  }
  if (!x.allFinite()) throw Error("ObsNormalizer::Observe: observation is not finite");
  const auto xd = x.cast<double>();
  sum_ += xd;
  sum_sq_ += xd.cwiseProduct(xd);
  ++count_;
  Refresh();
}

void ObsNormalizer::Refresh() {
  if (count_ == 0) {
    mean_.setZero();
    std_.setOnes();
    inv_std_.setOnes();
    return;
  }
  const double n = static_cast<double>(count_);
  const double floor = static_cast<double>(min_std_) * min_std_;
  for (int i = 0; i < dim(); ++i) {
    const double m = sum_[i] / n;
    const double var = std::max(sum_sq_[i] / n - m * m, floor);
    mean_[i] = static_cast<float>(m);
    std_[i] = static_cast<float>(std::sqrt(var));
    inv_std_[i] = 1.0f / std_[i];
  }
}

void ObsNormalizer::Apply(const Eigen::Ref<const Eigen::VectorXf>& x,
                          Eigen::Ref<Eigen::VectorXf> out) const {
  out = ((x - mean_).cwiseProduct(inv_std_)).cwiseMax(-clip_).cwiseMin(clip_);
}

void ObsNormalizer::ApplyInPlace(Eigen::Ref<Eigen::MatrixXf> m) const {
  m = ((m.colwise() - mean_).array().colwise() * inv_std_.array()).cwiseMax(-clip_).cwiseMin(clip_);
}

void ObsNormalizer::Save(Checkpoint* checkpoint, const std::string& section) const {
  SectionWriter w;
  w.U64(static_cast<uint64_t>(dim()));
  w.F32(clip_);
  w.F32(min_std_);
  w.I64(count_);
  for (int i = 0; i < dim(); ++i) w.F64(sum_[i]);
  for (int i = 0; i < dim(); ++i) w.F64(sum_sq_[i]);
  checkpoint->Put(section, w.Take());
}

void ObsNormalizer::Load(const Checkpoint& checkpoint, const std::string& section) {
  SectionReader r(checkpoint, section);
  const uint64_t stored_dim = r.U64();
  if (stored_dim != static_cast<uint64_t>(dim())) {
    r.Fail("dim is " + std::to_string(stored_dim) + " in the file, " + std::to_string(dim()) +
           " in this agent");
  }
  const float clip = r.F32(), min_std = r.F32();
  if (clip != clip_ || min_std != min_std_) {
    r.Fail("clip and min_std are " + std::to_string(clip) + ", " + std::to_string(min_std) +
           " in the file, " + std::to_string(clip_) + ", " + std::to_string(min_std_) +
           " in this agent");
  }
  const int64_t count = r.I64();
  if (count < 0) r.Fail("count is negative (" + std::to_string(count) + ")");
  if (r.remaining() != 2 * static_cast<size_t>(dim()) * sizeof(double)) {
    r.Fail("holds " + std::to_string(r.remaining()) + " bytes of sums, " +
           std::to_string(2 * dim() * sizeof(double)) + " expected");
  }
  Eigen::VectorXd sum(dim()), sum_sq(dim());
  for (int i = 0; i < dim(); ++i) sum[i] = r.F64();
  for (int i = 0; i < dim(); ++i) sum_sq[i] = r.F64();
  r.Finish();
  if (!sum.allFinite() || !sum_sq.allFinite() || (sum_sq.array() < 0.0).any()) {
    r.Fail("its sums are not finite, or a sum of squares is negative");
  }
  if (count == 0 && (sum.any() || sum_sq.any())) r.Fail("count is 0 but the sums are not");
  count_ = count;
  sum_ = sum;
  sum_sq_ = sum_sq;
  Refresh();
}

}  // namespace brhpo
