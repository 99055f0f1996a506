#include "agent/brhpo/subtask_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace brhpo {
namespace {

float MeanOf(double sum, int n) {
  return n > 0 ? static_cast<float>(sum / n) : std::numeric_limits<float>::quiet_NaN();
}

}  // namespace

void SubtaskStats::Clear() {
  count_ = 0;
  saturation_ = norm_ = reach_ = free_ = clipped_ = r_sum_ = 0;
  r_.clear();
}

void SubtaskStats::Add(const SubtaskSummary& s, bool free) {
  ++count_;
  saturation_ += s.saturation;
  norm_ += s.relative.norm();
  reach_ += (s.end - s.start).norm();
  free_ += free ? 1 : 0;
  clipped_ += s.clipped ? 1 : 0;
  r_sum_ += s.reachability;
  r_.push_back(s.reachability);
}

float SubtaskStats::MeanR() const { return MeanOf(r_sum_, count_); }
float SubtaskStats::Saturation() const { return MeanOf(saturation_, count_); }
float SubtaskStats::SubgoalNorm() const { return MeanOf(norm_, count_); }
float SubtaskStats::Reach() const { return MeanOf(reach_, count_); }
float SubtaskStats::FreeShare() const { return MeanOf(free_, count_); }
float SubtaskStats::ClippedShare() const { return MeanOf(clipped_, count_); }

float SubtaskStats::RQuantile(double p) const {
  if (r_.empty()) return std::numeric_limits<float>::quiet_NaN();
  std::vector<float> v = r_;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  return v[static_cast<size_t>(std::lround(pos))];
}

}  // namespace brhpo
