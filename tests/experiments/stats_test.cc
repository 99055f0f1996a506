// The statistics of `brhpo report` against values computed by hand (and, for the bootstrap,
// against what a percentile interval must satisfy).
#include "experiments/stats.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace brhpo::experiments {
namespace {

TEST(Stats, MeanStdStandardError) {
  const std::vector<double> x{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(Mean(x), 2.5);
  // Sum of squares 1.25 + 0.25 + 0.25 + 1.25 = 5; / (n - 1) = 5/3.
  EXPECT_DOUBLE_EQ(SampleStd(x), std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(StandardError(x), std::sqrt(5.0 / 3.0) / 2.0);
  EXPECT_DOUBLE_EQ(SampleStd({7}), 0.0);
  EXPECT_DOUBLE_EQ(StandardError({7}), 0.0);
  EXPECT_THROW(Mean({}), Error);
}

TEST(Stats, MedianAndQuantile) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  // numpy.percentile([1, 2, 3, 4, 5], 2.5) = 1 + 0.025 * 4 = 1.1
  EXPECT_DOUBLE_EQ(Quantile({5, 4, 3, 2, 1}, 0.025), 1.1);
  EXPECT_DOUBLE_EQ(Quantile({5, 4, 3, 2, 1}, 0.975), 4.9);
  EXPECT_DOUBLE_EQ(Quantile({2}, 0.3), 2.0);
}

TEST(Stats, InterquartileMeanIsScipyTrimMeanQuarter) {
  // n = 8: two cut at each end, mean of {3, 4, 5, 6} = 4.5 (the outliers do not count).
  EXPECT_DOUBLE_EQ(InterquartileMean({100, 1, 2, 3, 4, 5, 6, -50}), (2 + 3 + 4 + 5) / 4.0);
  // n = 5: int(1.25) = 1 cut at each end: mean of {0.2, 0.5, 0.9}.
  EXPECT_DOUBLE_EQ(InterquartileMean({0.0, 0.5, 1.0, 0.2, 0.9}), (0.2 + 0.5 + 0.9) / 3.0);
  // n = 3: int(0.75) = 0, the plain mean.
  EXPECT_DOUBLE_EQ(InterquartileMean({0, 0, 1}), 1.0 / 3.0);
  // n = 4: one cut at each end.
  EXPECT_DOUBLE_EQ(InterquartileMean({0, 1, 0.5, 0.25}), (0.25 + 0.5) / 2.0);
  EXPECT_THROW(InterquartileMean({}), Error);
}

TEST(Stats, PooledIqmFlattensTasks) {
  // rliable's aggregate_iqm: trim_mean over every run of every task.
  const TaskScores tasks{{0, 1, 2, 3}, {4, 5, 6, 7}};
  EXPECT_DOUBLE_EQ(PooledIqm(tasks), (2 + 3 + 4 + 5) / 4.0);
}

TEST(Stats, ProbabilityOfImprovementByHand) {
  // One task: x = {1, 2}, y = {1, 0}. Pairs: (1,1) tie 0.5, (1,0) 1, (2,1) 1, (2,0) 1 -> 3.5/4.
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement({{1, 2}}, {{1, 0}}), 3.5 / 4.0);
  // Two tasks: the first as above, the second x always below y (0): mean 3.5/8.
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement({{1, 2}, {0, 0, 0}}, {{1, 0}, {1}}), 3.5 / 8.0);
  // Equal scores: 0.5. And P(X > Y) + P(Y > X) = 1.
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement({{0.3, 0.3}}, {{0.3}}), 0.5);
  const TaskScores a{{0.1, 0.7, 0.4}}, b{{0.2, 0.4}};
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(a, b) + ProbabilityOfImprovement(b, a), 1.0);
  EXPECT_THROW(ProbabilityOfImprovement({{1}}, {{1}, {2}}), Error);
  EXPECT_THROW(ProbabilityOfImprovement({{}}, {{1}}), Error);
}

TEST(Stats, StratifiedBootstrapResamplesWithinTasks) {
  // Task 1 has one run (5): within-task resampling keeps it in every replicate, and task 0's
  // two runs are drawn from {0, 1}. So each replicate's pooled mean is (a + b + 5) / 3 with
  // a, b in {0, 1}: 5/3 (probability 1/4), 6/3 (1/2) or 7/3 (1/4), and the 95 % interval is
  // [5/3, 7/3]. Resampling the three runs as one pool would give replicates down to 0.
  Rng rng(7);
  const TaskScores tasks{{0, 1}, {5}};
  const Interval ci = StratifiedBootstrapCi(tasks, PooledMean, 2000, rng);
  EXPECT_DOUBLE_EQ(ci.point, 2.0);
  EXPECT_DOUBLE_EQ(ci.lo, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(ci.hi, 7.0 / 3.0);
}

TEST(Stats, BootstrapIntervalBracketsAndIsReproducible) {
  const TaskScores tasks{{0.0, 0.13, 0.27, 0.5, 0.61, 0.9, 1.0}, {0.2, 0.33, 0.41, 0.47}};
  Rng a(11), b(11), c(12);
  const Interval x = StratifiedBootstrapCi(tasks, PooledIqm, 2000, a);
  const Interval y = StratifiedBootstrapCi(tasks, PooledIqm, 2000, b);
  const Interval z = StratifiedBootstrapCi(tasks, PooledIqm, 2000, c);
  EXPECT_EQ(x.lo, y.lo);  // same seed, same interval
  EXPECT_EQ(x.hi, y.hi);
  EXPECT_TRUE(x.lo != z.lo || x.hi != z.hi);  // another seed draws other replicates
  EXPECT_DOUBLE_EQ(x.point, PooledIqm(tasks));
  EXPECT_LE(x.lo, x.point);
  EXPECT_GE(x.hi, x.point);
  EXPECT_GT(x.hi - x.lo, 0.05);  // these scores spread: the interval is not a point
  // Bounded by the scores themselves.
  EXPECT_GE(x.lo, 0.0);
  EXPECT_LE(x.hi, 1.0);
  Rng d(1);
  EXPECT_THROW(StratifiedBootstrapCi({{1.0}, {}}, PooledMean, 10, d), Error);
  EXPECT_THROW(StratifiedBootstrapCi(tasks, PooledMean, 0, d), Error);
}

TEST(Stats, BootstrapOfOneRunPerTaskIsAPoint) {
  Rng rng(3);
  const Interval ci = StratifiedBootstrapCi({{0.25}, {0.75}}, PooledMean, 100, rng);
  EXPECT_DOUBLE_EQ(ci.lo, 0.5);
  EXPECT_DOUBLE_EQ(ci.hi, 0.5);
}

TEST(Stats, ProbabilityOfImprovementInterval) {
  Rng rng(5);
  // x always beats y on both tasks: every replicate is 1.
  const Interval all =
      ProbabilityOfImprovementCi({{1, 1}, {0.9}}, {{0, 0.1}, {0.2, 0.3}}, 300, rng);
  EXPECT_DOUBLE_EQ(all.point, 1.0);
  EXPECT_DOUBLE_EQ(all.lo, 1.0);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  const Interval mixed = ProbabilityOfImprovementCi({{0, 1, 0.5}}, {{0.2, 0.6}}, 2000, rng);
  EXPECT_LE(mixed.lo, mixed.point);
  EXPECT_GE(mixed.hi, mixed.point);
  EXPECT_GT(mixed.hi, mixed.lo);
}

}  // namespace
}  // namespace brhpo::experiments
