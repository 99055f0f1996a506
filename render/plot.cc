#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/csv.h"
#include "common/error.h"
#include "common/text.h"

namespace brhpo::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Nice tick step: 1, 2 or 5 times a power of ten, giving about `target` intervals.
double NiceStep(double range, int target) {
  if (!(range > 0)) return 1.0;
  const double raw = range / target;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

// An axis label of env steps: 250k, 1.5M.
std::string FormatSteps(double v) {
  const double a = std::fabs(v);
  if (a >= 1e6) return FormatNumber(v / 1e6) + "M";
  if (a >= 1e3) return FormatNumber(v / 1e3) + "k";
  return FormatNumber(v);
}

double Value(const EvalCurve& c, Metric m, size_t i) {
  switch (m) {
    case Metric::kSuccessFinal:
      return c.success_final[i];
    case Metric::kSuccess:
      return c.success[i];
    case Metric::kReachability:
      return c.reachability[i];
    case Metric::kFinalDistance:
      return c.final_distance[i];
  }
  return kNaN;
}

// Linear interpolation of a run's metric at step x; NaN outside its range or next to NaN.
double Interpolate(const EvalCurve& c, Metric m, double x) {
  const auto& s = c.step;
  if (s.empty() || x < s.front() || x > s.back()) return kNaN;
  const size_t hi = static_cast<size_t>(std::lower_bound(s.begin(), s.end(), x) - s.begin());
  if (s[hi] == x || hi == 0) return Value(c, m, hi);
  const size_t lo = hi - 1;
  const double t = (x - s[lo]) / (s[hi] - s[lo]);
  return (1 - t) * Value(c, m, lo) + t * Value(c, m, hi);
}

const Eigen::Vector3i kPalette[] = {
    {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
    {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};

cv::Scalar Rgb(const Eigen::Vector3i& c) { return cv::Scalar(c.x(), c.y(), c.z()); }

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// A panel's grid lines with their tick labels: x (env steps, labelled 250k) from x_min every
// x_step, y from y_min every y_step; labels `font_scale`, x ones `x_label_dy` px below the box,
// y ones `y_label_gap` px left of it.
void DrawGridAndTicks(cv::Mat& mat, const PlotPanel& pn, double x_step, double y_step,
                      double font_scale, int x_label_dy, int y_label_gap) {
  for (double x = pn.x_min; x <= pn.x_max + 1e-9 * pn.x_max; x += x_step) {
    const int px = static_cast<int>(std::lround(pn.ToPixel(x, 0).x()));
    cv::line(mat, {px, pn.top}, {px, pn.bottom}, kGrid, 1);
    const std::string label = FormatSteps(x);
    int base = 0;
    const cv::Size sz = cv::getTextSize(label, kFont, font_scale, 1, &base);
    cv::putText(mat, label, {px - sz.width / 2, pn.bottom + x_label_dy}, kFont, font_scale, kInk, 1,
                cv::LINE_AA);
  }
  for (double y = pn.y_min; y <= pn.y_max + 1e-9; y += y_step) {
    const int py = static_cast<int>(std::lround(pn.ToPixel(0, y).y()));
    cv::line(mat, {pn.left, py}, {pn.right, py}, kGrid, 1);
    const std::string label = FormatNumber(y);
    int base = 0;
    const cv::Size sz = cv::getTextSize(label, kFont, font_scale, 1, &base);
    cv::putText(mat, label, {pn.left - sz.width - y_label_gap, py + sz.height / 2}, kFont,
                font_scale, kInk, 1, cv::LINE_AA);
  }
}

// The part of the picture inside a panel's box (its edges included): curves drawn into it are
// clipped to the box.
cv::Mat BoxRoi(cv::Mat& mat, const PlotPanel& pn) {
  return mat(cv::Rect(pn.left, pn.top, pn.right - pn.left + 1, pn.bottom - pn.top + 1));
}

// One curve in a panel's box (roi = BoxRoi): with `band` and two points or more, the band from
// lo to hi (translucent); then the line through center, a dot for a single point.
void DrawCurve(cv::Mat& roi, const PlotPanel& pn, const std::vector<double>& step,
               const std::vector<double>& lo, const std::vector<double>& center,
               const std::vector<double>& hi, bool band, const cv::Scalar& color) {
  const cv::Point offset(pn.left, pn.top);
  auto at = [&](double x, double y) {
    const Eigen::Vector2f q = pn.ToPixel(x, y);
    return cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y()))) -
           offset;
  };
  if (band && step.size() >= 2) {
    std::vector<cv::Point> poly;
    for (size_t i = 0; i < step.size(); ++i) poly.push_back(at(step[i], hi[i]));
    for (size_t i = step.size(); i-- > 0;) poly.push_back(at(step[i], lo[i]));
    cv::Mat layer = roi.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, color, cv::LINE_AA);
    cv::addWeighted(layer, 0.22, roi, 0.78, 0.0, roi);
  }
  std::vector<cv::Point> line;
  for (size_t i = 0; i < step.size(); ++i) line.push_back(at(step[i], center[i]));
  if (line.size() == 1) {
    cv::circle(roi, line[0], 3, color, cv::FILLED, cv::LINE_AA);
  } else if (!line.empty()) {
    cv::polylines(roi, line, false, color, 2, cv::LINE_AA);
  }
}

// ---- PlotCurves' parts.
constexpr int kMarginL = 70, kMarginR = 20, kGap = 80, kMarginB = 50;
int TitleHeight(const PlotOptions& options) { return options.title.empty() ? 0 : 28; }

// Each group's statistics for the two panels (stats[p][g]), the largest step and the right
// panel's largest mean + s.e. (at least 1).
void AggregateGroups(const std::vector<CurveGroup>& groups, const Metric metrics[2],
                     std::vector<CurveStats> stats[2], double* x_max, double* r_max) {
  *x_max = 0.0;
  *r_max = 1.0;
  bool any = false;
  for (const CurveGroup& g : groups) {
    for (int p = 0; p < 2; ++p) {
      stats[p].push_back(Aggregate(g.runs, metrics[p]));
      const CurveStats& s = stats[p].back();
      for (size_t i = 0; i < s.step.size(); ++i) {
        any = true;
        *x_max = std::max(*x_max, s.step[i]);
        if (p == 1) *r_max = std::max(*r_max, s.mean[i] + s.sem[i]);
      }
    }
  }
  if (!any) throw Error("plot: the evaluation logs have no rows yet");
  if (*x_max <= 0) *x_max = 1;
}

// Where each legend entry (a swatch and its label) goes, as PlotLayout::legend says; y is the
// entry's row (0, 1, ...), turned into pixels by the caller.
std::vector<PlotLegendEntry> LegendPlaces(const std::vector<CurveGroup>& groups,
                                          const PlotOptions& options) {
  const int left = kMarginL, right = options.width - kMarginR;
  const int column = std::max(1, (right - left) / 3);
  std::vector<PlotLegendEntry> places;
  int x = left, row = 0;
  for (const CurveGroup& g : groups) {
    int base = 0;
    const int need = 30 + cv::getTextSize(g.label, kFont, 0.45, 1, &base).width;
    const int span = (need + 12 + column - 1) / column * column;
    if (x > left && x + span > right + 1) {
      x = left;
      ++row;
    }
    places.push_back(PlotLegendEntry{x, row, need});
    x += span;
  }
  return places;
}
int LegendTop(const PlotOptions& options, int row) {
  return 16 + TitleHeight(options) + row * 22 + 8;
}

// Two boxes side by side under the title and legend; the x axis to a nice step above x_max,
// the success panel 0..1, the right one to a nice step above r_max.
PlotLayout LayOutCurvePanels(const std::vector<CurveGroup>& groups, const PlotOptions& options,
                             const Metric metrics[2], double x_max, double r_max) {
  PlotLayout layout;
  const size_t n_groups = groups.size();
  layout.legend = LegendPlaces(groups, options);
  const int legend_rows = layout.legend.empty() ? 0 : layout.legend.back().y + 1;
  const int legend_h = 22 * legend_rows;
  for (PlotLegendEntry& e : layout.legend) e.y = LegendTop(options, e.y);
  const int top = 16 + TitleHeight(options) + legend_h + 26;  // room for the panel titles
  const int panel_w = (options.width - kMarginL - kMarginR - kGap) / 2;
  for (int p = 0; p < 2; ++p) {
    PlotPanel panel;
    panel.metric = metrics[p];
    panel.left = kMarginL + p * (panel_w + kGap);
    panel.right = panel.left + panel_w;
    panel.top = top;
    panel.bottom = options.height - kMarginB;
    const double x_step = NiceStep(x_max, 5);
    panel.x_min = 0;
    panel.x_max = std::ceil(x_max / x_step) * x_step;
    panel.y_min = 0;
    if (p == 0) {
      panel.y_max = 1.0;
    } else {
      const double y_step = NiceStep(r_max, 4);
      panel.y_max = std::ceil(r_max / y_step) * y_step;
    }
    layout.panels.push_back(panel);
  }
  for (size_t g = 0; g < n_groups; ++g) layout.colors.push_back(kPalette[g % 10]);
  return layout;
}

// A swatch and label per group under the title, three to a row while the labels fit
// (LegendPlaces).
void DrawCurvesLegend(cv::Mat& mat, const std::vector<CurveGroup>& groups,
                      const PlotLayout& layout) {
  for (size_t g = 0; g < groups.size(); ++g) {
    const int x = layout.legend[g].x;
    const int y = layout.legend[g].y;
    cv::line(mat, {x, y}, {x + 24, y}, Rgb(layout.colors[g]), 3, cv::LINE_AA);
    // The caller's label as given (brhpo plot already says how many seeds a group has).
    const std::string& label = groups[g].label;
    cv::putText(mat, label, {x + 30, y + 5}, kFont, 0.45, kInk, 1, cv::LINE_AA);
  }
}

}  // namespace

EvalCurve ReadEvalCsv(const std::string& path) {
  const CsvColumns csv = ReadCsvColumns(
      path, {"step", "success", "success_final", "final_distance", "return", "reachability"},
      "evaluation log", {"step"});
  EvalCurve curve;
  curve.source = path;
  curve.step = csv.values[0];
  curve.success = csv.values[1];
  curve.success_final = csv.values[2];
  curve.final_distance = csv.values[3];
  curve.episode_return = csv.values[4];
  curve.reachability = csv.values[5];
  for (size_t i = 0; i < csv.rows(); ++i) {
    if (!std::isfinite(curve.step[i]) || (i > 0 && curve.step[i] < curve.step[i - 1])) {
      throw Error(Location{path, csv.lines[i], csv.columns[0][i], "step"},
                  "steps must be finite and must not decrease");
    }
  }
  return curve;
}

Eigen::Vector2f PlotPanel::ToPixel(double x, double y) const {
  const double fx = (x - x_min) / (x_max - x_min);
  const double fy = (y - y_min) / (y_max - y_min);
  return Eigen::Vector2f(static_cast<float>(left + fx * (right - left)),
                         static_cast<float>(bottom - fy * (bottom - top)));
}

CurveStats Aggregate(const std::vector<EvalCurve>& runs, Metric metric) {
  CurveStats stats;
  const EvalCurve* shortest = nullptr;
  for (const EvalCurve& r : runs) {
    if (!r.step.empty() && (shortest == nullptr || r.step.size() < shortest->step.size())) {
      shortest = &r;
    }
  }
  if (shortest == nullptr) return stats;
  for (double x : shortest->step) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const EvalCurve& r : runs) {
      const double v = Interpolate(r, metric, x);
      if (!std::isfinite(v)) continue;
      sum += v;
      sum2 += v * v;
      ++n;
    }
    if (n == 0) continue;
    const double mean = sum / n;
    const double var = n > 1 ? std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) : 0.0;
    stats.step.push_back(x);
    stats.mean.push_back(mean);
    stats.sem.push_back(std::sqrt(var / n));
    stats.count.push_back(n);
  }
  return stats;
}

Image PlotCurves(const std::vector<CurveGroup>& groups, const PlotOptions& options,
                 PlotLayout* layout_out) {
  if (groups.empty()) throw Error("plot: no runs to plot");
  if (options.width < 300 || options.height < 200) {
    throw Error(Location{"", 0, 0, "plot size"}, "must be at least 300x200");
  }
  // ---- Statistics per group and panel, and the data ranges.
  if (options.right == Metric::kSuccess || options.right == Metric::kSuccessFinal) {
    throw Error(Location{"", 0, 0, "right panel"}, "must be reachability or final_distance");
  }
  const Metric metrics[2] = {Metric::kSuccessFinal, options.right};
  std::vector<CurveStats> stats[2];
  double x_max = 0.0, r_max = 1.0;
  AggregateGroups(groups, metrics, stats, &x_max, &r_max);
  const PlotLayout layout = LayOutCurvePanels(groups, options, metrics, x_max, r_max);

  // ---- Canvas, axes, grid and ticks.
  Image image(options.width, options.height);
  std::fill(image.rgb.begin(), image.rgb.end(), 255);
  cv::Mat mat(image.height, image.width, CV_8UC3, image.rgb.data());
  if (!options.title.empty()) {
    cv::putText(mat, options.title, cv::Point(kMarginL, 16 + 18), kFont, 0.65, kInk, 1,
                cv::LINE_AA);
  }
  const char* y_labels[2] = {"success rate (final step)", options.right == Metric::kFinalDistance
                                                              ? "mean final distance to the goal"
                                                              : "mean reachability R"};
  for (int p = 0; p < 2; ++p) {
    const PlotPanel& pn = layout.panels[static_cast<size_t>(p)];
    DrawGridAndTicks(mat, pn, NiceStep(pn.x_max - pn.x_min, 5), NiceStep(pn.y_max - pn.y_min, 4),
                     0.42, 18, 6);
    cv::rectangle(mat, {pn.left, pn.top}, {pn.right, pn.bottom}, kInk, 1);
    cv::putText(mat, "env steps", {(pn.left + pn.right) / 2 - 35, pn.bottom + 40}, kFont, 0.48,
                kInk, 1, cv::LINE_AA);
    cv::putText(mat, y_labels[p], {pn.left + 6, pn.top - 6}, kFont, 0.48, kInk, 1, cv::LINE_AA);
  }

  // ---- Curves: the standard-error band (translucent), then the mean line, clipped to the box.
  for (int p = 0; p < 2; ++p) {
    const PlotPanel& pn = layout.panels[static_cast<size_t>(p)];
    cv::Mat roi = BoxRoi(mat, pn);
    for (size_t g = 0; g < groups.size(); ++g) {
      const CurveStats& s = stats[p][g];
      if (s.step.empty()) continue;
      std::vector<double> lo, hi;
      bool band = false;
      for (size_t i = 0; i < s.step.size(); ++i) {
        lo.push_back(s.mean[i] - s.sem[i]);
        hi.push_back(s.mean[i] + s.sem[i]);
        band = band || s.sem[i] > 0;
      }
      DrawCurve(roi, pn, s.step, lo, s.mean, hi, band, Rgb(layout.colors[g]));
    }
  }

  // ---- Legend: a swatch and label per group, three per row.
  DrawCurvesLegend(mat, groups, layout);
  if (layout_out != nullptr) *layout_out = layout;
  return image;
}

Image PlotBandCurves(const std::vector<CurvePanel>& panels, const BandPlotOptions& options) {
  if (panels.empty()) throw Error("plot: no panels of curves");
  if (options.panel_width < 200 || options.panel_height < 150 || options.columns < 1) {
    throw Error(Location{"", 0, 0, "plot size"}, "panels must be at least 200x150");
  }
  for (const CurvePanel& p : panels) {
    bool any = false;
    for (const BandCurve& c : p.curves) {
      if (c.center.size() != c.step.size() || c.lo.size() != c.step.size() ||
          c.hi.size() != c.step.size()) {
        throw Error("plot: curve '" + c.label + "' has vectors of different lengths");
      }
      any = any || !c.step.empty();
    }
    if (!any) throw Error("plot: panel '" + p.title + "' has no curve with points");
  }
  const int cols = std::min<int>(options.columns, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const int title_h = options.title.empty() ? 0 : 30;
  Image image(cols * options.panel_width, title_h + rows * options.panel_height);
  std::fill(image.rgb.begin(), image.rgb.end(), 255);
  cv::Mat mat(image.height, image.width, CV_8UC3, image.rgb.data());
  if (!options.title.empty()) {
    cv::putText(mat, options.title, cv::Point(12, 22), kFont, 0.6, kInk, 1, cv::LINE_AA);
  }
  for (size_t p = 0; p < panels.size(); ++p) {
    const CurvePanel& panel = panels[p];
    const int ox = static_cast<int>(p % static_cast<size_t>(cols)) * options.panel_width;
    const int oy = title_h + static_cast<int>(p / static_cast<size_t>(cols)) * options.panel_height;
    const int legend_h = 18 * static_cast<int>(panel.curves.size());
    PlotPanel box;
    box.left = ox + 56;
    box.right = ox + options.panel_width - 16;
    box.top = oy + 28 + legend_h;
    box.bottom = oy + options.panel_height - 44;
    if (box.bottom - box.top < 40) box.top = box.bottom - 40;
    double x_max = 0;
    for (const BandCurve& c : panel.curves) {
      for (double x : c.step) x_max = std::max(x_max, x);
    }
    if (x_max <= 0) x_max = 1;
    const double xs = NiceStep(x_max, 4);
    box.x_min = 0;
    box.x_max = std::ceil(x_max / xs) * xs;
    box.y_min = 0;
    box.y_max = 1;
    // Axes, grid and ticks.
    DrawGridAndTicks(mat, box, xs, 0.25, 0.4, 16, 5);
    cv::rectangle(mat, {box.left, box.top}, {box.right, box.bottom}, kInk, 1);
    cv::putText(mat, panel.title, {ox + 10, oy + 18}, kFont, 0.5, kInk, 1, cv::LINE_AA);
    cv::putText(mat, "env steps", {(box.left + box.right) / 2 - 32, box.bottom + 36}, kFont, 0.45,
                kInk, 1, cv::LINE_AA);
    // Bands, then lines, clipped to the box.
    cv::Mat roi = BoxRoi(mat, box);
    for (size_t k = 0; k < panel.curves.size(); ++k) {
      const BandCurve& c = panel.curves[k];
      const cv::Scalar color = Rgb(kPalette[static_cast<size_t>(std::abs(c.color)) % 10]);
      DrawCurve(roi, box, c.step, c.lo, c.center, c.hi, true, color);
      const int ly = oy + 28 + 18 * static_cast<int>(k) + 4;
      cv::line(mat, {ox + 14, ly}, {ox + 36, ly}, color, 3, cv::LINE_AA);
      cv::putText(mat, c.label, {ox + 42, ly + 5}, kFont, 0.42, kInk, 1, cv::LINE_AA);
    }
  }
  return image;
}

Image PlotIntervals(const std::vector<IntervalRow>& rows, const IntervalPlotOptions& options) {
  if (rows.empty()) throw Error("plot: no rows of interval estimates");
  if (options.metrics.empty()) throw Error("plot: no metrics for the interval estimates");
  if (!(options.x_max > options.x_min)) throw Error("plot: the interval axis is empty");
  for (const IntervalRow& r : rows) {
    if (r.values.size() != options.metrics.size()) {
      throw Error("plot: row '" + r.label + "' has " + std::to_string(r.values.size()) +
                  " values for " + std::to_string(options.metrics.size()) + " metrics");
    }
  }
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  int label_w = options.label_width;
  if (label_w <= 0) {
    for (const IntervalRow& r : rows) {
      int base = 0;
      label_w = std::max(label_w, cv::getTextSize(r.label, font, 0.45, 1, &base).width + 20);
    }
  }
  const int title_h = options.title.empty() ? 0 : 30;
  const int head = title_h + 26, foot = 36;
  const int n_rows = static_cast<int>(rows.size());
  const int n_metrics = static_cast<int>(options.metrics.size());
  Image image(label_w + n_metrics * options.metric_width + 10,
              head + n_rows * options.row_height + foot);
  std::fill(image.rgb.begin(), image.rgb.end(), 255);
  cv::Mat mat(image.height, image.width, CV_8UC3, image.rgb.data());
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  if (!options.title.empty()) {
    cv::putText(mat, options.title, cv::Point(12, 22), font, 0.6, ink, 1, cv::LINE_AA);
  }
  for (int r = 0; r < n_rows; ++r) {
    const int cy = head + r * options.row_height + options.row_height / 2;
    cv::putText(mat, rows[static_cast<size_t>(r)].label, {10, cy + 5}, font, 0.45, ink, 1,
                cv::LINE_AA);
  }
  for (int m = 0; m < n_metrics; ++m) {
    PlotPanel box;
    box.left = label_w + m * options.metric_width + 10;
    box.right = label_w + (m + 1) * options.metric_width - 10;
    box.top = head;
    box.bottom = head + n_rows * options.row_height;
    box.x_min = options.x_min;
    box.x_max = options.x_max;
    box.y_min = 0;
    box.y_max = 1;
    const double xs = NiceStep(box.x_max - box.x_min, 4);
    for (double x = box.x_min; x <= box.x_max + 1e-9; x += xs) {
      const int px = static_cast<int>(std::lround(box.ToPixel(x, 0).x()));
      cv::line(mat, {px, box.top}, {px, box.bottom}, grid, 1);
      const std::string label = FormatNumber(x);
      int base = 0;
      const cv::Size sz = cv::getTextSize(label, font, 0.4, 1, &base);
      cv::putText(mat, label, {px - sz.width / 2, box.bottom + 16}, font, 0.4, ink, 1, cv::LINE_AA);
    }
    cv::rectangle(mat, {box.left, box.top}, {box.right, box.bottom}, ink, 1);
    int base = 0;
    const std::string& name = options.metrics[static_cast<size_t>(m)];
    const cv::Size sz = cv::getTextSize(name, font, 0.5, 1, &base);
    cv::putText(mat, name, {(box.left + box.right - sz.width) / 2, head - 8}, font, 0.5, ink, 1,
                cv::LINE_AA);
    for (int r = 0; r < n_rows; ++r) {
      const IntervalRow& row = rows[static_cast<size_t>(r)];
      const IntervalValue& v = row.values[static_cast<size_t>(m)];
      const cv::Scalar color = Rgb(kPalette[static_cast<size_t>(std::abs(row.color)) % 10]);
      const int cy = head + r * options.row_height + options.row_height / 2;
      auto px = [&](double x) {
        x = std::clamp(x, box.x_min, box.x_max);
        return static_cast<int>(std::lround(box.ToPixel(x, 0).x()));
      };
      if (!std::isfinite(v.point)) continue;
      const int h = std::max(3, options.row_height / 4);
      cv::Mat layer = mat.clone();
      cv::rectangle(layer, {px(v.lo), cy - h}, {std::max(px(v.hi), px(v.lo) + 1), cy + h}, color,
                    cv::FILLED);
      cv::addWeighted(layer, 0.55, mat, 0.45, 0.0, mat);
      cv::line(mat, {px(v.point), cy - h - 2}, {px(v.point), cy + h + 2}, ink, 2);
    }
  }
  return image;
}

Image StackVertically(const std::vector<Image>& images) {
  int w = 0, h = 0;
  for (const Image& im : images) {
    w = std::max(w, im.width);
    h += im.height;
  }
  if (w == 0 || h == 0) throw Error("plot: nothing to stack");
  Image out(w, h);
  std::fill(out.rgb.begin(), out.rgb.end(), 255);
  int y0 = 0;
  for (const Image& im : images) {
    for (int y = 0; y < im.height; ++y) {
      std::copy_n(im.rgb.begin() + static_cast<std::ptrdiff_t>(y) * im.width * 3, im.width * 3,
                  out.rgb.begin() + (static_cast<std::ptrdiff_t>(y0 + y) * w) * 3);
    }
    y0 += im.height;
  }
  return out;
}

}  // namespace brhpo::render
