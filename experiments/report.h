// `brhpo report`: finished (or partly finished) runs read from their run directories,
// grouped by world, algorithm and config minus the seed, and aggregated over seeds the way
// Agarwal et al. (2021) recommend (experiments/stats.h): mean +- standard error, median, and
// the IQM with a 95 % stratified-bootstrap interval; the probability of improvement between
// variants; Markdown tables; and the data of the report's picture as plain numbers.
//
// The score of one run is the mean success_final of its last three evaluations (the paper's
// measure, as bench/learning.sh computes "final"), with the same mean of any-step success
// beside it.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "experiments/stats.h"

namespace brhpo::experiments {

// One run directory's small files: config.txt (key = value lines) and eval.csv.
struct RunResult {
  std::string dir;
  std::vector<std::pair<std::string, std::string>> config;  // config.txt, in file order
  std::string world;  // the config's world, reduced to its file stem
  std::string algo;
  std::string seed;
  int64_t budget = 0;  // the config's steps
  // train.csv's last row: the wall-clock seconds of training so far (evaluations included)
  // and its env step; NaN and 0 without a train.csv.
  double wall_s = 0;
  int64_t train_step = 0;
  // eval.csv, one entry per evaluation.
  std::vector<double> step, success_final, success, final_distance, reachability;
  // R over the subtasks begun before each episode's first success (eval.csv's r_to_success,
  // written from 2026-12-24); NaN where the file or a row has none.
  std::vector<double> r_to_success;

  int64_t last_step() const { return step.empty() ? 0 : static_cast<int64_t>(step.back()); }
  bool finished() const { return !step.empty() && last_step() >= budget; }
  // The config's value of key, or "" when it has none.
  std::string Get(const std::string& key) const;
};

// Reads <dir>/config.txt and <dir>/eval.csv. Throws brhpo::Error naming the file (and the line
// and field) when either is missing or malformed, or when config.txt lacks world, algo, seed
// or steps.
RunResult ReadRunResult(const std::string& dir);

// The run directories under the paths given: a path holding config.txt is a run; any other
// folder contributes its sub-folders that hold one (a sweep's output root), in name order.
// Throws brhpo::Error naming a path that does not exist, or a folder with no run in it.
std::vector<std::string> FindRunDirs(const std::vector<std::string>& paths);

// Config keys that do not change what a run learns, or only how long it runs: runs that
// differ only in these are seeds of one config.
bool SeedLikeKey(const std::string& key);

// Grouping runs by their config, for `brhpo report` and `brhpo plot` alike. A run as plain
// data: the world and algorithm its label starts with, and its settings (config.txt's keys and
// values; none for a run known only by its eval.csv file, whose path is then its world).
struct SettingsRun {
  std::string world;
  std::string algo;
  std::vector<std::pair<std::string, std::string>> settings;
};
struct SettingsGroup {
  std::vector<size_t> runs;  // indices into the runs given, in order
  // The algo plus " key=value" for each setting (not seed-like, not world or algo) in which
  // the group's first run differs from the first run of another group of the same world and
  // algorithm (a key a run lacks has the value ""): what tells the group from its neighbours.
  std::string variant;
  std::string label;  // world + " " + variant; a run without settings: its world (the file)
};
// Runs whose settings are equal apart from the seed-like keys (SeedLikeKey) form one group,
// in the order first seen; a run without settings groups only with the same world (file).
std::vector<SettingsGroup> GroupBySettings(const std::vector<SettingsRun>& runs);
// A group's label as `brhpo plot` writes it: label, then " (N seeds)" when N > 1 runs.
std::string PlotLabel(const SettingsGroup& group);

// Per-run figures over the last `last_evals` evaluations.
struct RunScore {
  double final_success = 0;  // mean success_final
  double any_success = 0;    // mean success (any step)
  double final_distance = 0;
  double reachability = 0;  // NaN for runs without subgoals (flat SAC)
  double r_to_success = 0;  // over the evaluations that have it; NaN when none does
  double first_solved = 0;  // first evaluation step with success_final >= 0.5; NaN if none
};
RunScore ScoreRun(const RunResult& run, int last_evals = 3);

struct ReportOptions {
  int last_evals = 3;         // evaluations averaged into a run's score
  int bootstrap_reps = 2000;  // replicates of each bootstrap interval
  uint64_t seed = 0;          // the bootstrap's Rng seed (a report is reproducible)
  double confidence = 0.95;
};

struct GroupCurve {
  std::vector<double> step;    // the evaluation steps every run of the group has
  std::vector<double> iqm;     // IQM of success_final over the runs at each step
  std::vector<double> lo, hi;  // its 95 % bootstrap interval
};

struct GroupSummary {
  std::string world, algo;
  std::string variant;       // algo plus the settings that tell it from other groups of its world
  std::string label;         // world + " " + variant
  std::vector<size_t> runs;  // indices into Report::runs, seeds in the order read
  int finished = 0;          // runs at their budget
  int64_t min_step = 0;      // the fewest steps evaluated by a run of the group
  double mean = 0, se = 0, median = 0;  // of the runs' final success
  Interval iqm;                         // IQM with its stratified-bootstrap interval
  Interval mean_ci, median_ci;          // bootstrap intervals of the mean and median
  double any_mean = 0, any_se = 0;      // any-step success over seeds
  double distance_mean = 0, distance_se = 0;
  double reach_mean = 0;  // NaN when no run has R
  GroupCurve curve;
};

// P(X > Y) for two variants over the worlds both were run on.
struct Comparison {
  std::string x, y;
  std::vector<std::string> worlds;
  Interval probability;
};

// A variant over every world it was run on: the pooled IQM with a stratified-bootstrap
// interval (strata: the worlds); only for variants run on at least two worlds.
struct VariantAggregate {
  std::string variant;
  std::vector<std::string> worlds;
  int runs = 0;
  Interval iqm;
};

struct Report {
  ReportOptions options;
  std::vector<RunResult> runs;
  std::vector<RunScore> scores;  // per run
  std::vector<GroupSummary> groups;
  std::vector<Comparison> comparisons;
  std::vector<VariantAggregate> aggregates;
};

// Groups and aggregates runs. Throws brhpo::Error when there is no run, or a run has no
// evaluation yet (naming its eval.csv).
Report BuildReport(std::vector<RunResult> runs, const ReportOptions& options = {});

// The report as Markdown: the groups table, the comparisons, the variant aggregates and the
// per-run table, each with a line saying what it holds.
std::string FormatMarkdown(const Report& report);

}  // namespace brhpo::experiments
