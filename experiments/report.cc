#include "experiments/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "common/csv.h"
#include "common/error.h"
#include "common/file_util.h"
#include "common/text.h"
#include "experiments/run_state.h"

namespace brhpo::experiments {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// FNV-1a: a stable 64-bit hash of a group's label, so that each group's bootstrap draws its
// own stream (adding a group to a report leaves the others' intervals as they were).
uint64_t StableHash(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string Fixed(double v, int digits = 2) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string PlusMinus(double mean, double se) { return Fixed(mean) + " +- " + Fixed(se); }

std::string IntervalText(const Interval& i) {
  return Fixed(i.point) + " [" + Fixed(i.lo) + ", " + Fixed(i.hi) + "]";
}

// "2h26m" (hours and minutes of wall time), "-" when unknown.
std::string WallText(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t / 60) % 60);
  return buf;
}

double MeanOrNaN(const std::vector<double>& x) {
  std::vector<double> finite;
  for (double v : x) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  return finite.empty() ? kNaN : Mean(finite);
}

}  // namespace

std::string RunResult::Get(const std::string& key) const {
  for (const auto& [k, v] : config) {
    if (k == key) return v;
  }
  return "";
}

RunResult ReadRunResult(const std::string& dir) {
  RunResult run;
  run.dir = dir;
  // ---- config.txt: key = value lines, # comments.
  const std::string config_path = (fs::path(dir) / "config.txt").string();
  std::ifstream in(config_path);
  if (!in) throw Error(Location{config_path, 0, 0, ""}, "cannot read the run's config");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    const size_t eq = t.find('=');
    if (eq == std::string::npos) {
      throw Error(Location{config_path, line_no, 1, ""}, "expected 'key = value', got '" + t + "'");
    }
    run.config.emplace_back(Trim(t.substr(0, eq)), Trim(t.substr(eq + 1)));
  }
  for (const char* key : {"world", "algo", "seed", "steps"}) {
    if (run.Get(key).empty()) {
      throw Error(Location{config_path, 0, 0, key}, "missing (is this a brhpo run directory?)");
    }
  }
  run.world = fs::path(run.Get("world")).stem().string();
  run.algo = run.Get("algo");
  run.seed = run.Get("seed");
  try {
    run.budget = std::stoll(run.Get("steps"));
  } catch (const std::exception&) {
    throw Error(Location{config_path, 0, 0, "steps"}, "not a whole number: " + run.Get("steps"));
  }
  // ---- train.csv's last complete row (a run being written may have a partial one).
  const CsvTail train = LastRowOf((fs::path(dir) / "train.csv").string());
  run.wall_s = train.Get("wall_s");
  const double train_step = train.Get("step");
  run.train_step = std::isfinite(train_step) ? static_cast<int64_t>(train_step) : 0;
  // ---- eval.csv
  // r_to_success is newer than most committed runs: NaN where the file has no such column.
  const CsvColumns csv = ReadCsvColumns(
      (fs::path(dir) / "eval.csv").string(),
      {"step", "success_final", "success", "final_distance", "reachability", "r_to_success"},
      "evaluation log", {"step", "success_final", "success"}, {"r_to_success"});
  run.step = csv.values[0];
  run.success_final = csv.values[1];
  run.success = csv.values[2];
  run.final_distance = csv.values[3];
  run.reachability = csv.values[4];
  run.r_to_success = csv.values[5];
  for (size_t i = 1; i < run.step.size(); ++i) {
    if (!(run.step[i] > run.step[i - 1])) {
      throw Error(Location{csv.path, csv.lines[i], csv.columns[0][i], "step"},
                  "evaluation steps must increase");
    }
  }
  return run;
}

std::vector<std::string> FindRunDirs(const std::vector<std::string>& paths) {
  std::vector<std::string> dirs;
  for (const std::string& p : paths) {
    if (IsFile(fs::path(p) / "config.txt")) {
      dirs.push_back(p);
      continue;
    }
    if (!IsDir(p)) throw Error(Location{p, 0, 0, ""}, "no such run directory or sweep folder");
    std::vector<std::string> found;
    std::error_code ec;
    for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec)) {
      if (IsFile(it->path() / "config.txt")) found.push_back(it->path().string());
    }
    if (found.empty()) {
      throw Error(Location{p, 0, 0, ""},
                  "neither a run directory (no config.txt) nor a folder of runs");
    }
    std::sort(found.begin(), found.end());
    dirs.insert(dirs.end(), found.begin(), found.end());
  }
  return dirs;
}

bool SeedLikeKey(const std::string& key) {
  return key == "seed" || key == "threads" || key == "steps" || key == "checkpoint_every" ||
         key == "record_episodes";
}

std::vector<SettingsGroup> GroupBySettings(const std::vector<SettingsRun>& runs) {
  std::vector<std::string> keys;
  std::vector<SettingsGroup> groups;
  for (size_t i = 0; i < runs.size(); ++i) {
    std::string key;
    for (const auto& kv : runs[i].settings) {
      if (!SeedLikeKey(kv.first)) key += kv.first + "=" + kv.second + "\n";
    }
    if (runs[i].settings.empty()) key = "file:" + runs[i].world;
    size_t g = 0;
    while (g < keys.size() && keys[g] != key) ++g;
    if (g == keys.size()) {
      keys.push_back(key);
      groups.emplace_back();
    }
    groups[g].runs.push_back(i);
  }
  auto value_of = [](const SettingsRun& run, const std::string& key) -> std::string {
    for (const auto& kv : run.settings) {
      if (kv.first == key) return kv.second;
    }
    return "";
  };
  for (SettingsGroup& g : groups) {
    const SettingsRun& first = runs[g.runs.front()];
    if (first.settings.empty()) {
      g.label = first.world;
      continue;
    }
    g.variant = first.algo;
    for (const auto& kv : first.settings) {
      const std::string& k = kv.first;
      if (SeedLikeKey(k) || k == "world" || k == "algo") continue;
      bool differs = false;
      for (const SettingsGroup& o : groups) {
        const SettingsRun& other = runs[o.runs.front()];
        if (&o == &g || other.settings.empty() || other.world != first.world ||
            other.algo != first.algo) {
          continue;
        }
        differs = differs || value_of(other, k) != kv.second;
      }
      if (differs) g.variant += " " + k + "=" + kv.second;
    }
    g.label = first.world + " " + g.variant;
  }
  return groups;
}

std::string PlotLabel(const SettingsGroup& group) {
  if (group.runs.size() < 2) return group.label;
  return group.label + " (" + std::to_string(group.runs.size()) + " seeds)";
}

RunScore ScoreRun(const RunResult& run, int last_evals) {
  RunScore s;
  const size_t n = run.step.size();
  const size_t m = std::min(n, static_cast<size_t>(std::max(1, last_evals)));
  auto tail_mean = [&](const std::vector<double>& v) {
    return MeanOrNaN(std::vector<double>(v.end() - static_cast<std::ptrdiff_t>(m), v.end()));
  };
  s.final_success = tail_mean(run.success_final);
  s.any_success = tail_mean(run.success);
  s.final_distance = tail_mean(run.final_distance);
  s.reachability = tail_mean(run.reachability);
  s.r_to_success = tail_mean(run.r_to_success);
  s.first_solved = kNaN;
  for (size_t i = 0; i < n; ++i) {
    if (run.success_final[i] >= 0.5) {
      s.first_solved = run.step[i];
      break;
    }
  }
  return s;
}

namespace {

// The groups: world, algo and every config key except the seed-like ones, in order seen (the
// world as its file stem); the variant names what tells a group from the others of its world
// and algo (GroupBySettings, as `brhpo plot` groups its lines).
void FormGroups(Report* report) {
  std::vector<SettingsRun> settings;
  for (const RunResult& r : report->runs) {
    SettingsRun s{r.world, r.algo, r.config};
    for (auto& kv : s.settings) {
      if (kv.first == "world") kv.second = r.world;
    }
    settings.push_back(std::move(s));
  }
  for (const SettingsGroup& sg : GroupBySettings(settings)) {
    GroupSummary g;
    g.world = report->runs[sg.runs.front()].world;
    g.algo = report->runs[sg.runs.front()].algo;
    g.runs = sg.runs;
    g.variant = sg.variant;
    g.label = sg.label;
    report->groups.push_back(std::move(g));
  }
}

// The curve: the steps every run evaluated at, the IQM over runs and its interval.
void FillGroupCurve(const Report& report, const ReportOptions& options, Rng& rng, GroupSummary* g) {
  const RunResult& first = report.runs[g->runs.front()];
  for (size_t e = 0; e < first.step.size(); ++e) {
    const double x = first.step[e];
    std::vector<double> at;
    for (size_t i : g->runs) {
      const RunResult& r = report.runs[i];
      const auto it = std::find(r.step.begin(), r.step.end(), x);
      if (it == r.step.end()) break;
      const double v = r.success_final[static_cast<size_t>(it - r.step.begin())];
      if (std::isfinite(v)) at.push_back(v);
    }
    if (at.size() != g->runs.size()) continue;
    const Interval ci = StratifiedBootstrapCi(TaskScores{at}, PooledIqm, options.bootstrap_reps,
                                              rng, options.confidence);
    g->curve.step.push_back(x);
    g->curve.iqm.push_back(ci.point);
    g->curve.lo.push_back(ci.lo);
    g->curve.hi.push_back(ci.hi);
  }
}

// A group's statistics over its seeds, then its curve (one bootstrap stream per group).
void SummarizeGroup(const Report& report, const ReportOptions& options, GroupSummary* g) {
  Rng rng(options.seed ^ StableHash(g->label));
  std::vector<double> final, any, dist, reach;
  g->min_step = report.runs[g->runs.front()].last_step();
  for (size_t i : g->runs) {
    const RunScore& s = report.scores[i];
    final.push_back(s.final_success);
    any.push_back(s.any_success);
    dist.push_back(s.final_distance);
    if (std::isfinite(s.reachability)) reach.push_back(s.reachability);
    g->finished += report.runs[i].finished() ? 1 : 0;
    g->min_step = std::min(g->min_step, report.runs[i].last_step());
  }
  g->mean = Mean(final);
  g->se = StandardError(final);
  g->median = Median(final);
  const TaskScores one{final};
  g->iqm = StratifiedBootstrapCi(one, PooledIqm, options.bootstrap_reps, rng, options.confidence);
  g->mean_ci =
      StratifiedBootstrapCi(one, PooledMean, options.bootstrap_reps, rng, options.confidence);
  g->median_ci =
      StratifiedBootstrapCi(one, PooledMedian, options.bootstrap_reps, rng, options.confidence);
  g->any_mean = Mean(any);
  g->any_se = StandardError(any);
  std::vector<double> finite_dist;
  for (double d : dist) {
    if (std::isfinite(d)) finite_dist.push_back(d);
  }
  g->distance_mean = finite_dist.empty() ? kNaN : Mean(finite_dist);
  g->distance_se = finite_dist.empty() ? kNaN : StandardError(finite_dist);
  g->reach_mean = reach.empty() ? kNaN : Mean(reach);
  FillGroupCurve(report, options, rng, g);
}

// The distinct values of a group field (variant, world), in the order seen.
std::vector<std::string> Distinct(const std::vector<GroupSummary>& groups,
                                  std::string GroupSummary::*field) {
  std::vector<std::string> out;
  for (const GroupSummary& g : groups) {
    if (std::find(out.begin(), out.end(), g.*field) == out.end()) out.push_back(g.*field);
  }
  return out;
}

// The final-success scores of a variant's runs on one world.
std::vector<double> VariantScores(const Report& report, const std::string& variant,
                                  const std::string& world) {
  std::vector<double> s;
  for (const GroupSummary& g : report.groups) {
    if (g.variant != variant || g.world != world) continue;
    for (size_t i : g.runs) s.push_back(report.scores[i].final_success);
  }
  return s;
}

// P(X > Y) for each pair of variants, over the worlds both were run on.
void CompareVariants(const std::vector<std::string>& variants,
                     const std::vector<std::string>& worlds, Report* report) {
  const ReportOptions& options = report->options;
  for (size_t a = 0; a < variants.size(); ++a) {
    for (size_t b = a + 1; b < variants.size(); ++b) {
      Comparison c;
      c.x = variants[a];
      c.y = variants[b];
      TaskScores x, y;
      for (const std::string& w : worlds) {
        std::vector<double> sx = VariantScores(*report, c.x, w),
                            sy = VariantScores(*report, c.y, w);
        if (sx.empty() || sy.empty()) continue;
        c.worlds.push_back(w);
        x.push_back(sx);
        y.push_back(sy);
      }
      if (c.worlds.empty()) continue;
      Rng rng(options.seed ^ StableHash("P(" + c.x + " > " + c.y + ")"));
      c.probability =
          ProbabilityOfImprovementCi(x, y, options.bootstrap_reps, rng, options.confidence);
      report->comparisons.push_back(c);
    }
  }
}

// Each variant's pooled IQM over the worlds it was run on (two or more).
void AggregateVariants(const std::vector<std::string>& variants,
                       const std::vector<std::string>& worlds, Report* report) {
  const ReportOptions& options = report->options;
  for (const std::string& v : variants) {
    VariantAggregate agg;
    agg.variant = v;
    TaskScores tasks;
    for (const std::string& w : worlds) {
      std::vector<double> s = VariantScores(*report, v, w);
      if (s.empty()) continue;
      agg.worlds.push_back(w);
      agg.runs += static_cast<int>(s.size());
      tasks.push_back(s);
    }
    if (tasks.size() < 2) continue;
    Rng rng(options.seed ^ StableHash("aggregate " + v));
    agg.iqm =
        StratifiedBootstrapCi(tasks, PooledIqm, options.bootstrap_reps, rng, options.confidence);
    report->aggregates.push_back(agg);
  }
}

}  // namespace

Report BuildReport(std::vector<RunResult> runs, const ReportOptions& options) {
  if (runs.empty()) throw Error("report: no runs");
  Report report;
  report.options = options;
  report.runs = std::move(runs);
  for (const RunResult& r : report.runs) {
    if (r.step.empty()) {
      throw Error(Location{(fs::path(r.dir) / "eval.csv").string(), 0, 0, ""},
                  "no evaluation yet: nothing to report for this run");
    }
    report.scores.push_back(ScoreRun(r, options.last_evals));
  }

  // ---- Groups and their variants.
  FormGroups(&report);

  // ---- Per group: the statistics over seeds and the curve.
  for (GroupSummary& g : report.groups) SummarizeGroup(report, options, &g);

  // ---- Variants over worlds: comparisons and pooled aggregates.
  const std::vector<std::string> variants = Distinct(report.groups, &GroupSummary::variant);
  const std::vector<std::string> worlds = Distinct(report.groups, &GroupSummary::world);
  CompareVariants(variants, worlds, &report);
  AggregateVariants(variants, worlds, &report);
  return report;
}

std::string FormatMarkdown(const Report& report) {
  const ReportOptions& o = report.options;
  const std::string pct = FormatNumber(o.confidence * 100);
  const std::string last = std::to_string(o.last_evals);
  std::string md;
  md +=
      "Per group (world, algorithm and config minus the seed and the keys the algorithm never "
      "reads). A run's score is its mean "
      "success_final over the last " +
      last + " evaluations; over the seeds: mean +- standard error, median, and the IQM with its " +
      pct + " % stratified-bootstrap interval (" + std::to_string(o.bootstrap_reps) +
      " replicates, seed " + std::to_string(o.seed) +
      "); any-step success and final distance as mean +- s.e.:\n\n";
  md += "| world | variant | runs | done | steps | success_final | median | IQM [" + pct +
        " % CI] | any-step success | final distance | mean R |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const GroupSummary& g : report.groups) {
    md += "| " + g.world + " | " + g.variant + " | " + std::to_string(g.runs.size()) + " | " +
          std::to_string(g.finished) + " | " + std::to_string(g.min_step) + " | " +
          PlusMinus(g.mean, g.se) + " | " + Fixed(g.median) + " | " + IntervalText(g.iqm) + " | " +
          PlusMinus(g.any_mean, g.any_se) + " | " + PlusMinus(g.distance_mean, g.distance_se) +
          " | " + Fixed(g.reach_mean) + " |\n";
  }
  md += "\n(steps: the fewest evaluated by a run of the group; done: runs at their budget.)\n";
  if (!report.comparisons.empty()) {
    md +=
        "\nProbability of improvement P(X > Y) on the worlds both were run on (the mean over "
        "worlds of P(x > y) + 0.5 P(x = y) over pairs of runs), with its " +
        pct + " % stratified-bootstrap interval:\n\n";
    md += "| X | Y | worlds | P(X > Y) [" + pct + " % CI] |\n|---|---|---|---|\n";
    for (const Comparison& c : report.comparisons) {
      std::string ws;
      for (const std::string& w : c.worlds) ws += (ws.empty() ? "" : ", ") + w;
      md += "| " + c.x + " | " + c.y + " | " + ws + " | " + IntervalText(c.probability) + " |\n";
    }
  }
  if (!report.aggregates.empty()) {
    md += "\nOver worlds: the IQM of every run's score, with its " + pct +
          " % stratified-bootstrap interval (runs resampled within each world):\n\n";
    md += "| variant | worlds | runs | IQM [" + pct + " % CI] |\n|---|---|---|---|\n";
    for (const VariantAggregate& a : report.aggregates) {
      std::string ws;
      for (const std::string& w : a.worlds) ws += (ws.empty() ? "" : ", ") + w;
      md += "| " + a.variant + " | " + ws + " | " + std::to_string(a.runs) + " | " +
            IntervalText(a.iqm) + " |\n";
    }
  }
  md += "\nPer run (final: mean success_final of the last " + last +
        " evaluations; any: the same for success at any step; first: the first evaluation "
        "with success_final >= 0.5; R to success: the mean R over the subtasks begun before "
        "their episode's first success, where eval.csv has it):\n\n";
  md +=
      "| run | world | variant | seed | steps | final | any | first | mean R | R to success | "
      "final distance | wall | env steps/s "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const GroupSummary& g : report.groups) {
    for (size_t i : g.runs) {
      const RunResult& r = report.runs[i];
      const RunScore& s = report.scores[i];
      md += "| " + fs::path(r.dir).filename().string() + " | " + g.world + " | " + g.variant +
            " | " + r.seed + " | " + std::to_string(r.last_step()) +
            (r.finished() ? "" : " of " + std::to_string(r.budget)) + " | " +
            Fixed(s.final_success) + " | " + Fixed(s.any_success) + " | " +
            (std::isfinite(s.first_solved) ? std::to_string(static_cast<int64_t>(s.first_solved))
                                           : "-") +
            " | " + Fixed(s.reachability, 3) + " | " + Fixed(s.r_to_success, 3) + " | " +
            Fixed(s.final_distance) + " | " + WallText(r.wall_s) + " | " +
            (r.wall_s > 0 ? Fixed(static_cast<double>(r.train_step) / r.wall_s, 0) : "-") + " |\n";
    }
  }
  return md;
}

}  // namespace brhpo::experiments
