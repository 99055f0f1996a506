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
  bool any = false;
  for (const CurveGroup& g : groups) {
    for (int p = 0; p < 2; ++p) {
      stats[p].push_back(Aggregate(g.runs, metrics[p]));
      const CurveStats& s = stats[p].back();
      for (size_t i = 0; i < s.step.size(); ++i) {
        any = true;
        x_max = std::max(x_max, s.step[i]);
        if (p == 1) r_max = std::max(r_max, s.mean[i] + s.sem[i]);
      }
    }
  }
  if (!any) throw Error("plot: the evaluation logs have no rows yet");
  if (x_max <= 0) x_max = 1;

  PlotLayout layout;
  const int title_h = options.title.empty() ? 0 : 28;
  const int legend_h = 22 * static_cast<int>((groups.size() + 2) / 3);
  const int margin_l = 70, margin_r = 20, gap = 80, margin_b = 50;
  const int top = 16 + title_h + legend_h + 26;  // room for the panel titles above the boxes
  const int panel_w = (options.width - margin_l - margin_r - gap) / 2;
  for (int p = 0; p < 2; ++p) {
    PlotPanel panel;
    panel.metric = metrics[p];
    panel.left = margin_l + p * (panel_w + gap);
    panel.right = panel.left + panel_w;
    panel.top = top;
    panel.bottom = options.height - margin_b;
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
  for (size_t g = 0; g < groups.size(); ++g) layout.colors.push_back(kPalette[g % 10]);

  // ---- Canvas, axes, grid and ticks.
  Image image(options.width, options.height);
  std::fill(image.rgb.begin(), image.rgb.end(), 255);
  cv::Mat mat(image.height, image.width, CV_8UC3, image.rgb.data());
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  if (!options.title.empty()) {
    cv::putText(mat, options.title, cv::Point(margin_l, 16 + 18), font, 0.65, ink, 1, cv::LINE_AA);
  }
  const char* y_labels[2] = {"success rate (final step)", options.right == Metric::kFinalDistance
                                                              ? "mean final distance to the goal"
                                                              : "mean reachability R"};
  for (int p = 0; p < 2; ++p) {
    const PlotPanel& pn = layout.panels[static_cast<size_t>(p)];
    const double xs = NiceStep(pn.x_max - pn.x_min, 5);
    for (double x = pn.x_min; x <= pn.x_max + 1e-9 * pn.x_max; x += xs) {
      const int px = static_cast<int>(std::lround(pn.ToPixel(x, 0).x()));
      cv::line(mat, {px, pn.top}, {px, pn.bottom}, grid, 1);
      const std::string label = FormatSteps(x);
      int base = 0;
      const cv::Size sz = cv::getTextSize(label, font, 0.42, 1, &base);
      cv::putText(mat, label, {px - sz.width / 2, pn.bottom + 18}, font, 0.42, ink, 1, cv::LINE_AA);
    }
    const double ys = NiceStep(pn.y_max - pn.y_min, 4);
    for (double y = pn.y_min; y <= pn.y_max + 1e-9; y += ys) {
      const int py = static_cast<int>(std::lround(pn.ToPixel(0, y).y()));
      cv::line(mat, {pn.left, py}, {pn.right, py}, grid, 1);
      const std::string label = FormatNumber(y);
      int base = 0;
      const cv::Size sz = cv::getTextSize(label, font, 0.42, 1, &base);
      cv::putText(mat, label, {pn.left - sz.width - 6, py + sz.height / 2}, font, 0.42, ink, 1,
                  cv::LINE_AA);
    }
    cv::rectangle(mat, {pn.left, pn.top}, {pn.right, pn.bottom}, ink, 1);
    cv::putText(mat, "env steps", {(pn.left + pn.right) / 2 - 35, pn.bottom + 40}, font, 0.48, ink,
                1, cv::LINE_AA);
    cv::putText(mat, y_labels[p], {pn.left + 6, pn.top - 6}, font, 0.48, ink, 1, cv::LINE_AA);
  }

  // ---- Curves: the standard-error band (translucent), then the mean line, clipped to the box.
  for (int p = 0; p < 2; ++p) {
    const PlotPanel& pn = layout.panels[static_cast<size_t>(p)];
    cv::Mat roi = mat(cv::Rect(pn.left, pn.top, pn.right - pn.left + 1, pn.bottom - pn.top + 1));
    const cv::Point offset(pn.left, pn.top);
    for (size_t g = 0; g < groups.size(); ++g) {
      const CurveStats& s = stats[p][g];
      if (s.step.empty()) continue;
      const cv::Scalar color = Rgb(layout.colors[g]);
      auto at = [&](double x, double y) {
        const Eigen::Vector2f q = pn.ToPixel(x, y);
        return cv::Point(static_cast<int>(std::lround(q.x())),
                         static_cast<int>(std::lround(q.y()))) -
               offset;
      };
      bool band = false;
      for (double e : s.sem) band = band || e > 0;
      if (band && s.step.size() >= 2) {
        std::vector<cv::Point> poly;
        for (size_t i = 0; i < s.step.size(); ++i)
          poly.push_back(at(s.step[i], s.mean[i] + s.sem[i]));
        for (size_t i = s.step.size(); i-- > 0;)
          poly.push_back(at(s.step[i], s.mean[i] - s.sem[i]));
        cv::Mat layer = roi.clone();
        cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, color, cv::LINE_AA);
        cv::addWeighted(layer, 0.22, roi, 0.78, 0.0, roi);
      }
      std::vector<cv::Point> line;
      for (size_t i = 0; i < s.step.size(); ++i) line.push_back(at(s.step[i], s.mean[i]));
      if (line.size() == 1) {
        cv::circle(roi, line[0], 3, color, cv::FILLED, cv::LINE_AA);
      } else {
        cv::polylines(roi, line, false, color, 2, cv::LINE_AA);
      }
    }
  }

  // ---- Legend: a swatch and label per group, three per row.
  for (size_t g = 0; g < groups.size(); ++g) {
    const int row = static_cast<int>(g / 3), col = static_cast<int>(g % 3);
    const int x = margin_l + col * ((options.width - margin_l - margin_r) / 3);
    const int y = 16 + title_h + row * 22 + 8;
    cv::line(mat, {x, y}, {x + 24, y}, Rgb(layout.colors[g]), 3, cv::LINE_AA);
    // The caller's label as given (brhpo plot already says how many seeds a group has).
    const std::string& label = groups[g].label;
    cv::putText(mat, label, {x + 30, y + 5}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  if (layout_out != nullptr) *layout_out = layout;
  return image;
}

}  // namespace brhpo::render
