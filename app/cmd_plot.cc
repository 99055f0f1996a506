// `brhpo plot` and `brhpo world preview`, the pictures made from files alone: argument parsing
// and wiring of the runs' eval.csv and config (agent/brhpo/run_directory.h), their grouping by
// config (experiments/report.h) and the plot (render/plot.h); of a world file
// (worlds/loader/world_loader.h) and its preview (render/world_scene.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "agent/brhpo/run_directory.h"
#include "app/commands.h"
#include "experiments/report.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/plot.h"
#include "render/world_scene.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::app {
namespace {

struct PreviewArgs {
  std::string world, out, size, camera;
  bool grid_labels = false;
};

void RunPreview(const PreviewArgs& a) {
  const WorldSpec spec = LoadWorldByNameOrPath(a.world);
  render::PreviewOptions options;
  if (!a.camera.empty()) options.camera = render::ParseCameraKind(a.camera);
  if (!a.size.empty()) render::ParseImageSize(a.size, "--size", &options.width, &options.height);
  options.grid_labels = a.grid_labels;
  const render::Image image = render::RenderWorldPreview(spec, options);
  const std::string out = a.out.empty() ? spec.name + "-preview.png" : a.out;
  render::WritePng(image, out);
  std::printf("%s (%dx%d)\n", out.c_str(), image.width, image.height);
}

struct PlotArgs {
  std::vector<std::string> runs;
  std::string out = "curves.png", title, size, right = "reachability";
};

void RunPlot(const PlotArgs& a) {
  std::vector<experiments::SettingsRun> runs;
  std::vector<render::EvalCurve> curves;
  for (const std::string& run : a.runs) {
    const EvalLog log = FindEvalLog(run);
    runs.push_back({log.world, log.algo, log.config});
    curves.push_back(render::ReadEvalCsv(log.eval_csv));
  }
  std::vector<render::CurveGroup> groups;
  for (const experiments::SettingsGroup& g : experiments::GroupBySettings(runs)) {
    groups.push_back({experiments::PlotLabel(g), {}});
    for (size_t i : g.runs) groups.back().runs.push_back(curves[i]);
  }
  render::PlotOptions options;
  options.title = a.title;
  render::ParseImageSize(a.size, "--size", &options.width, &options.height);
  if (a.right == "final_distance") options.right = render::Metric::kFinalDistance;
  render::WritePng(render::PlotCurves(groups, options), a.out);
  std::printf("%s (%zu runs in %zu groups)\n", a.out.c_str(), a.runs.size(), groups.size());
  for (const render::CurveGroup& g : groups) {
    std::printf("  %s: %zu run%s\n", g.label.c_str(), g.runs.size(), g.runs.size() == 1 ? "" : "s");
  }
}

}  // namespace

void RegisterPlotCommands(CLI::App& app) {
  auto p = std::make_shared<PlotArgs>();
  const render::PlotOptions plot_defaults;
  p->size = std::to_string(plot_defaults.width) + "x" + std::to_string(plot_defaults.height);
  CLI::App* plot = app.add_subcommand(
      "plot",
      "Evaluation success and mean R (or final distance) against env steps, one line per run; "
      "runs whose config.txt differ only in the seed are averaged (mean +- standard error)");
  plot->add_option("runs", p->runs, "run directories (or eval.csv files)")->required();
  plot->add_option("-o,--out", p->out, "PNG file")->capture_default_str();
  plot->add_option("--title", p->title, "title above the panels");
  plot->add_option("--size", p->size, "WIDTHxHEIGHT")->capture_default_str();
  plot->add_option("--right", p->right,
                   "right panel: reachability (mean R) or final_distance (mean distance to the "
                   "goal at the end of the evaluation episodes)")
      ->check(CLI::IsMember({"reachability", "final_distance"}))
      ->capture_default_str();
  plot->callback([p] { RunPlot(*p); });

  auto w = std::make_shared<PreviewArgs>();
  CLI::App* preview =
      WorldGroup(app)->add_subcommand("preview", "Draw a world from above into a PNG");
  preview->add_option("file", w->world, "world file (*.yaml) or shipped world name")->required();
  preview->add_option("-o,--out", w->out, "PNG file (default <world>-preview.png)");
  preview->add_option("--size", w->size, "WIDTHxHEIGHT (default 800 wide, the maze's aspect)");
  preview->add_option("--camera", w->camera, "top, follow or fixed (default top for mazes)");
  preview->add_flag("--grid-labels", w->grid_labels,
                    "write the x of each column and the y of each row along the grid's edges");
  preview->callback([w] { RunPreview(*w); });
}

}  // namespace brhpo::app
