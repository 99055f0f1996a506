#include "experiments/stats.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace brhpo::experiments {
namespace {

void RequireScores(const std::vector<double>& x, const char* what) {
  if (x.empty()) throw Error(std::string(what) + ": no scores");
}

std::vector<double> Pool(const TaskScores& tasks) {
  std::vector<double> all;
  for (const std::vector<double>& t : tasks) all.insert(all.end(), t.begin(), t.end());
  return all;
}

// One task's runs drawn with replacement (as many as it has).
std::vector<double> Resample(const std::vector<double>& runs, Rng& rng) {
  std::vector<double> out(runs.size());
  for (double& v : out) v = runs[rng.UniformInt(runs.size())];
  return out;
}

void CheckBootstrap(int reps, double confidence) {
  if (reps < 1) throw Error("bootstrap: the number of replicates must be at least 1");
  if (!(confidence > 0 && confidence < 1)) {
    throw Error("bootstrap: the confidence must be in (0, 1)");
  }
}

Interval PercentileInterval(double point, std::vector<double> replicates, double confidence) {
  const double tail = (1 - confidence) / 2;
  Interval ci;
  ci.point = point;
  ci.lo = Quantile(replicates, tail);
  ci.hi = Quantile(std::move(replicates), 1 - tail);
  return ci;
}

}  // namespace

double Mean(const std::vector<double>& x) {
  RequireScores(x, "mean");
  double sum = 0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double SampleStd(const std::vector<double>& x) {
  RequireScores(x, "standard deviation");
  if (x.size() < 2) return 0;
  const double m = Mean(x);
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

double StandardError(const std::vector<double>& x) {
  return SampleStd(x) / std::sqrt(static_cast<double>(x.size()));
}

double Quantile(std::vector<double> x, double q) {
  RequireScores(x, "quantile");
  std::sort(x.begin(), x.end());
  const double pos = q * static_cast<double>(x.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, x.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return x[lo] + frac * (x[hi] - x[lo]);
}

double Median(const std::vector<double>& x) { return Quantile(x, 0.5); }

double InterquartileMean(const std::vector<double>& x) {
  RequireScores(x, "IQM");
  std::vector<double> s = x;
  std::sort(s.begin(), s.end());
  // trim_mean(x, 0.25): int(0.25 * n) scores cut from each end.
  const size_t cut = s.size() / 4;
  double sum = 0;
  for (size_t i = cut; i < s.size() - cut; ++i) sum += s[i];
  return sum / static_cast<double>(s.size() - 2 * cut);
}

double PooledIqm(const TaskScores& tasks) { return InterquartileMean(Pool(tasks)); }
double PooledMean(const TaskScores& tasks) { return Mean(Pool(tasks)); }
double PooledMedian(const TaskScores& tasks) { return Median(Pool(tasks)); }

Interval StratifiedBootstrapCi(const TaskScores& tasks, const Aggregate& aggregate, int reps,
                               Rng& rng, double confidence) {
  CheckBootstrap(reps, confidence);
  if (tasks.empty()) throw Error("bootstrap: no tasks");
  for (const std::vector<double>& t : tasks) {
    if (t.empty()) throw Error("bootstrap: a task has no runs");
  }
  // Each replicate: every task's runs resampled within the task, then the aggregate.
  std::vector<double> replicates(static_cast<size_t>(reps));
  TaskScores sample(tasks.size());
  for (double& r : replicates) {
    for (size_t t = 0; t < tasks.size(); ++t) sample[t] = Resample(tasks[t], rng);
    r = aggregate(sample);
  }
  return PercentileInterval(aggregate(tasks), std::move(replicates), confidence);
}

double ProbabilityOfImprovement(const TaskScores& x, const TaskScores& y) {
  if (x.size() != y.size()) {
    throw Error("probability of improvement: the two algorithms have different task counts");
  }
  if (x.empty()) throw Error("probability of improvement: no tasks");
  double sum = 0;
  for (size_t t = 0; t < x.size(); ++t) {
    if (x[t].empty() || y[t].empty()) {
      throw Error("probability of improvement: a task has no runs of one algorithm");
    }
    // (1 / NM) sum_i sum_j [x_i > y_j] + 0.5 [x_i = y_j]
    double wins = 0;
    for (double xi : x[t]) {
      for (double yj : y[t]) wins += xi > yj ? 1.0 : (xi == yj ? 0.5 : 0.0);
    }
    sum += wins / static_cast<double>(x[t].size() * y[t].size());
  }
  return sum / static_cast<double>(x.size());
}

Interval ProbabilityOfImprovementCi(const TaskScores& x, const TaskScores& y, int reps, Rng& rng,
                                    double confidence) {
  CheckBootstrap(reps, confidence);
  const double point = ProbabilityOfImprovement(x, y);
  std::vector<double> replicates(static_cast<size_t>(reps));
  TaskScores bx(x.size()), by(y.size());
  for (double& r : replicates) {
    for (size_t t = 0; t < x.size(); ++t) {
      bx[t] = Resample(x[t], rng);
      by[t] = Resample(y[t], rng);
    }
    r = ProbabilityOfImprovement(bx, by);
  }
  return PercentileInterval(point, std::move(replicates), confidence);
}

}  // namespace brhpo::experiments
