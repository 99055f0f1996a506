// `brhpo report RUNS...|SWEEP_DIR`: argument parsing and wiring of experiments/report.h (the
// aggregates and the Markdown) and render/plot.h (the picture, from the report's plain numbers).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/run_directory.h"
#include "app/commands.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "experiments/report.h"
#ifdef BRHPO_WITH_RENDER
#include "render/image.h"
#include "render/plot.h"
#endif

namespace brhpo::app {
namespace {

namespace ex = brhpo::experiments;

struct ReportArgs {
  std::vector<std::string> runs;
  std::string out = "report";
  int bootstrap = 2000;
  uint64_t seed = 0;
  int last = 3;
  bool no_picture = false;
};

#ifdef BRHPO_WITH_RENDER
// The picture: one panel of curves per world (IQM of success_final over seeds with its 95 %
// band, a colour per variant), then the interval estimates of each group.
void WritePicture(const ex::Report& report, const std::string& path) {
  std::vector<std::string> variants, worlds;
  for (const ex::GroupSummary& g : report.groups) {
    if (std::find(variants.begin(), variants.end(), g.variant) == variants.end()) {
      variants.push_back(g.variant);
    }
    if (std::find(worlds.begin(), worlds.end(), g.world) == worlds.end()) worlds.push_back(g.world);
  }
  auto color_of = [&](const std::string& v) {
    return static_cast<int>(std::find(variants.begin(), variants.end(), v) - variants.begin());
  };
  std::vector<render::CurvePanel> panels;
  for (const std::string& w : worlds) {
    render::CurvePanel panel{w, {}};
    for (const ex::GroupSummary& g : report.groups) {
      if (g.world != w) continue;
      panel.curves.push_back({g.variant + " (" + std::to_string(g.runs.size()) + ")",
                              color_of(g.variant), g.curve.step, g.curve.iqm, g.curve.lo,
                              g.curve.hi});
    }
    panels.push_back(panel);
  }
  render::BandPlotOptions curves;
  curves.title = "success_final at each evaluation: IQM over seeds, 95 % bootstrap band";
  std::vector<render::IntervalRow> rows;
  for (const ex::GroupSummary& g : report.groups) {
    auto value = [](const ex::Interval& i) { return render::IntervalValue{i.point, i.lo, i.hi}; };
    rows.push_back({g.label + " (" + std::to_string(g.runs.size()) + ")",
                    color_of(g.variant),
                    {value(g.median_ci), value(g.iqm), value(g.mean_ci)}});
  }
  render::IntervalPlotOptions intervals;
  intervals.metrics = {"Median", "IQM", "Mean"};
  intervals.title = "final success_final per group: point and 95 % stratified-bootstrap CI";
  const render::Image image = render::StackVertically(
      {render::PlotBandCurves(panels, curves), render::PlotIntervals(rows, intervals)});
  render::WritePng(image, path);
}
#endif

void RunReport(const ReportArgs& a) {
  ex::ReportOptions options;
  options.bootstrap_reps = a.bootstrap;
  options.seed = a.seed;
  options.last_evals = a.last;
  std::vector<ex::RunResult> runs;
  for (const std::string& dir : ex::FindRunDirs(a.runs)) {
    runs.push_back(ex::ReadRunResult(dir));
    // The settings as resume, eval and plot read them (ReadRunConfig): a key that an older
    // config.txt lacks takes the value it had before the key existed, so that runs of one
    // configuration written by two builds form one group; the keys the run's algorithm never
    // reads are left out (KeysIgnoredBy). A config this build cannot read is grouped as
    // written.
    try {
      runs.back().config = ConfigValuesRead(ReadRunConfig(dir));
    } catch (const Error&) {
    }
  }
  const ex::Report report = ex::BuildReport(std::move(runs), options);
  const std::string md = ex::FormatMarkdown(report);
  std::fputs(md.c_str(), stdout);
  WriteFileAtomically(a.out + ".md", md);
  std::printf("\n(%zu runs in %zu groups: %s.md", report.runs.size(), report.groups.size(),
              a.out.c_str());
#ifdef BRHPO_WITH_RENDER
  if (!a.no_picture) {
    WritePicture(report, a.out + ".png");
    std::printf(", %s.png", a.out.c_str());
  }
#else
  if (!a.no_picture) std::printf("; no picture: built with BRHPO_WITH_RENDER=OFF");
#endif
  std::printf(")\n");
}

}  // namespace

void RegisterReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Aggregate runs over seeds (mean +- s.e., median, IQM with a stratified-bootstrap CI, "
      "probability of improvement): a Markdown table and a picture");
  cmd->add_option("runs", args->runs, "run directories, or folders of runs (a sweep's out)")
      ->required();
  cmd->add_option("--out,-o", args->out, "writes OUT.md and OUT.png")->capture_default_str();
  cmd->add_option("--bootstrap", args->bootstrap, "bootstrap replicates per interval")
      ->check(CLI::Range(100, 1000000))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "the bootstrap's random seed")->capture_default_str();
  cmd->add_option("--last", args->last, "evaluations averaged into a run's score")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--no-picture", args->no_picture, "write only the Markdown");
  cmd->callback([args] { RunReport(*args); });
}

}  // namespace brhpo::app
