// Learning curves: reading a run's eval.csv and plotting evaluation success and mean
// reachability R against env steps, one line per run or per group of seeds (mean with a
// shaded band of +- one standard error).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "render/image.h"

namespace brhpo::render {

// The evaluation columns of eval.csv (agent/brhpo writes it): step, success, success_final,
// final_distance, return, reachability. Other columns are allowed and ignored.
struct EvalCurve {
  std::string source;                  // the file read
  std::vector<double> step;            // env steps of training at each evaluation (rows)
  std::vector<double> success;         // success rate in [0, 1] (rows)
  std::vector<double> success_final;   // (rows)
  std::vector<double> final_distance;  // (rows)
  std::vector<double> episode_return;  // (rows) column "return"
  std::vector<double> reachability;    // mean R (rows); NaN where the agent has none
};

// Reads eval.csv. Throws brhpo::Error naming the file, the line and the column on: an empty
// file, a missing column, a row with the wrong number of fields, a field that is not a number,
// or steps that decrease. A file with a header and no rows gives an empty curve.
EvalCurve ReadEvalCsv(const std::string& path);

// Runs that share a config (same world and algorithm), drawn as one line.
struct CurveGroup {
  std::string label;
  std::vector<EvalCurve> runs;
};

// kSuccessFinal: success at the episode's last step (the paper's measure, the left panel);
// kSuccess: success at any step.
enum class Metric { kSuccessFinal, kSuccess, kReachability, kFinalDistance };

// Mean and standard error across the runs of a group, on the steps of the run with the fewest
// rows (the others interpolated linearly; NaN values are left out). One run: sem = 0.
struct CurveStats {
  std::vector<double> step;
  std::vector<double> mean;
  std::vector<double> sem;
  std::vector<int> count;  // runs contributing at each step
};
CurveStats Aggregate(const std::vector<EvalCurve>& runs, Metric metric);

struct PlotOptions {
  int width = 1100;   // px
  int height = 440;   // px
  std::string title;  // optional, above the panels
  // The right panel: mean R (default) or the mean final distance to the goal, the one to read
  // while success is still 0.
  Metric right = Metric::kReachability;
};

// Where data lands in the picture, for tests and callers that annotate it.
struct PlotPanel {
  Metric metric = Metric::kSuccessFinal;
  int left = 0, top = 0, right = 0, bottom = 0;  // the axes' box, px
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  Eigen::Vector2f ToPixel(double x, double y) const;
};
struct PlotLegendEntry {
  int x = 0, y = 0;  // where its swatch starts (the left end of its line), px
  int width = 0;     // swatch and label, px
};
struct PlotLayout {
  std::vector<PlotPanel> panels;        // success, then options.right
  std::vector<Eigen::Vector3i> colors;  // RGB 0..255 of each group's line, in order
  // One per group, in order, under the title: three to a row while the labels fit in a third
  // of the picture; a longer label takes as many thirds as it needs, and an entry that would
  // pass the right margin starts a new row (the panels move down).
  std::vector<PlotLegendEntry> legend;
};

// Two panels side by side: the final-step success rate (0..1, the paper's measure) and
// options.right (mean R or final distance) against env steps. Throws brhpo::Error when there is
// no group or no group has any row, or when options.right is a success rate.
Image PlotCurves(const std::vector<CurveGroup>& groups, const PlotOptions& options,
                 PlotLayout* layout = nullptr);

// ---- Plots of aggregates computed elsewhere (`brhpo report`): plain numbers in, a picture out.

// One line with its band: a centre (e.g. the IQM over seeds) and an interval at each step.
struct BandCurve {
  std::string label;
  int color = 0;             // index into the palette, so a variant has one colour everywhere
  std::vector<double> step;  // env steps (points)
  std::vector<double> center, lo, hi;  // (points), in [0, 1]
};
// One panel of curves (for example one world's variants) with its title.
struct CurvePanel {
  std::string title;
  std::vector<BandCurve> curves;
};
struct BandPlotOptions {
  int panel_width = 420;   // px, per panel
  int panel_height = 300;  // px, per panel
  int columns = 3;         // panels per row
  std::string title;       // optional, above the panels (say what the 0..1 axis is)
};
// Panels in rows of options.columns: each a 0..1 axis against env steps, each curve's band
// drawn translucent under its line, and a legend of the panel's curves. Throws brhpo::Error when
// there is no panel, a panel has no curve with points, or a curve's vectors differ in length.
Image PlotBandCurves(const std::vector<CurvePanel>& panels, const BandPlotOptions& options);

// Interval estimates: for each row (a group) and each metric (a column of panels), a point
// and its interval on a common 0..1 axis, the way rliable draws aggregate metrics.
struct IntervalValue {
  double point = 0, lo = 0, hi = 0;
};
struct IntervalRow {
  std::string label;
  int color = 0;                      // index into the palette
  std::vector<IntervalValue> values;  // one per metric
};
struct IntervalPlotOptions {
  std::vector<std::string> metrics;  // the column titles ("Median", "IQM", "Mean")
  int metric_width = 260;            // px per metric column
  int row_height = 34;               // px per row
  int label_width = 0;               // px for the row labels; 0: sized to the longest label
  std::string title;
  double x_min = 0, x_max = 1;  // the common axis
};
// Throws brhpo::Error when there is no row or no metric, or a row has another number of values
// than there are metrics.
Image PlotIntervals(const std::vector<IntervalRow>& rows, const IntervalPlotOptions& options);

// Images one above the other on a white canvas as wide as the widest, left-aligned.
Image StackVertically(const std::vector<Image>& images);

}  // namespace brhpo::render
