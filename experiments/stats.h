// The statistics of `brhpo report`, with the definitions of Agarwal et al., "Deep RL at the Edge
// of the Statistical Precipice" (NeurIPS 2021) and its library rliable:
//   - IQM: the interquartile mean, the mean of the middle 50 % of the scores (scipy's
//     trim_mean(x, 0.25): floor(n / 4) scores cut from each end of the sorted scores);
//   - stratified bootstrap: each replicate resamples the runs of each task with replacement,
//     within the task, and recomputes the aggregate; the 95 % interval is the 2.5th and 97.5th
//     percentiles of the replicates (linear interpolation between order statistics, numpy's
//     default);
//   - probability of improvement P(X > Y): the mean over tasks of
//     (1 / (N M)) sum_i sum_j ([x_i > y_j] + 0.5 [x_i = y_j]).
// Scores are plain numbers; a task is a vector of run scores. Every random draw takes the
// caller's Rng, so a report with the same seed is the same report.
#pragma once

#include <functional>
#include <vector>

#include "common/rng.h"

namespace brhpo::experiments {

// Each function below throws brhpo::Error on an empty input (there is nothing to estimate).
double Mean(const std::vector<double>& x);
// Sample standard deviation (n - 1 denominator); 0 for one score.
double SampleStd(const std::vector<double>& x);
// Standard error of the mean: SampleStd / sqrt(n); 0 for one score.
double StandardError(const std::vector<double>& x);
double Median(const std::vector<double>& x);
double InterquartileMean(const std::vector<double>& x);
// The q-quantile (q in [0, 1]) with linear interpolation: index q (n - 1) of the sorted scores.
double Quantile(std::vector<double> x, double q);

// Scores of runs by task: tasks[t] holds the scores of task t's runs (any number, at least one).
using TaskScores = std::vector<std::vector<double>>;
// An aggregate of the scores of all tasks (for example the IQM of every run of every task).
using Aggregate = std::function<double(const TaskScores&)>;

// Pooled aggregates over all runs of all tasks, as rliable's aggregate_iqm (trim_mean over the
// flattened score matrix) and the mean and median of the pooled scores.
double PooledIqm(const TaskScores& tasks);
double PooledMean(const TaskScores& tasks);
double PooledMedian(const TaskScores& tasks);

struct Interval {
  double point = 0;  // the aggregate of the scores as they are
  double lo = 0;     // the 2.5th percentile of the bootstrap replicates (for 95 %)
  double hi = 0;     // the 97.5th percentile
};

// The stratified-bootstrap percentile interval of `aggregate` at `confidence` (0.95 for 95 %)
// with `reps` replicates drawn from rng. Throws brhpo::Error when a task has no run, reps < 1
// or confidence is outside (0, 1).
Interval StratifiedBootstrapCi(const TaskScores& tasks, const Aggregate& aggregate, int reps,
                               Rng& rng, double confidence = 0.95);

// P(X > Y) averaged over tasks; x[t] and y[t] are the two algorithms' run scores on task t.
// Throws brhpo::Error when the task counts differ or a task has no run of either.
double ProbabilityOfImprovement(const TaskScores& x, const TaskScores& y);
// The same with a stratified bootstrap interval: each replicate resamples x's and y's runs
// independently within each task (rliable's StratifiedIndependentBootstrap).
Interval ProbabilityOfImprovementCi(const TaskScores& x, const TaskScores& y, int reps, Rng& rng,
                                    double confidence = 0.95);

}  // namespace brhpo::experiments
