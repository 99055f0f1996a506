// Learning-curve plots from synthetic eval.csv files: parsing, errors, aggregation, and curves
// drawn where the data says.
#include "render/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.h"

namespace brhpo::render {
namespace {

std::string WriteCsv(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("brhpo_render_plot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

// success_final = scale * step / 100000 (success at any step 0.1), reachability = 1 - scale * step
// / 200000, every 10,000 steps.
std::string LinearCsv(double success_scale = 1.0) {
  std::string text = "step,success,success_final,final_distance,return,reachability,extra\n";
  for (int i = 0; i <= 10; ++i) {
    const double step = 10000.0 * i;
    text += std::to_string(static_cast<int>(step)) + "," + "0.1," +
            std::to_string(success_scale * step / 100000.0) + ",3.5,-120," +
            std::to_string(1.0 - success_scale * step / 200000.0) + ",x\n";
  }
  return text;
}

std::string ErrorOf(const std::string& text) {
  try {
    ReadEvalCsv(WriteCsv("bad.csv", text));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ReadEvalCsv, ReadsTheColumnsByName) {
  const EvalCurve c = ReadEvalCsv(WriteCsv("eval.csv", LinearCsv()));
  ASSERT_EQ(c.step.size(), 11u);
  EXPECT_DOUBLE_EQ(c.step[3], 30000.0);
  EXPECT_NEAR(c.success_final[3], 0.3, 1e-9);
  EXPECT_NEAR(c.success[3], 0.1, 1e-9);
  EXPECT_NEAR(c.reachability[10], 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(c.episode_return[0], -120.0);
  EXPECT_DOUBLE_EQ(c.final_distance[0], 3.5);
}

TEST(ReadEvalCsv, EmptyFieldsAreMissingValues) {
  const EvalCurve c = ReadEvalCsv(WriteCsv(
      "sac.csv", "step,success,success_final,final_distance,return,reachability\n0,0,0,1,2,\n"));
  ASSERT_EQ(c.reachability.size(), 1u);
  EXPECT_TRUE(std::isnan(c.reachability[0]));
}

TEST(ReadEvalCsv, BadFilesNameTheFileLineAndColumn) {
  EXPECT_NE(ErrorOf("").find("bad.csv:1: error: empty file"), std::string::npos) << ErrorOf("");
  const std::string missing = ErrorOf("step,success,return\n0,0,0\n");
  EXPECT_NE(missing.find(":1: error: success_final: missing column"), std::string::npos) << missing;
  const std::string header = "step,success,success_final,final_distance,return,reachability\n";
  const std::string word = ErrorOf(header + "0,0,0,1,2,0\n10,abc,0,1,2,0\n");
  EXPECT_NE(word.find("bad.csv:3:4: error: success: expected a number, got 'abc'"),
            std::string::npos)
      << word;
  const std::string fields = ErrorOf(header + "0,0,0\n");
  EXPECT_NE(fields.find("bad.csv:2: error: expected 6 fields"), std::string::npos) << fields;
  const std::string back = ErrorOf(header + "10,0,0,1,2,0\n5,0,0,1,2,0\n");
  EXPECT_NE(back.find("bad.csv:3:1: error: step: steps must be finite and must not decrease"),
            std::string::npos)
      << back;
  EXPECT_THROW(ReadEvalCsv("/nonexistent/eval.csv"), Error);
}

TEST(Aggregate, MeanAndStandardErrorAcrossSeeds) {
  const EvalCurve a = ReadEvalCsv(WriteCsv("a.csv", LinearCsv(1.0)));
  const EvalCurve b = ReadEvalCsv(WriteCsv("b.csv", LinearCsv(0.5)));
  const CurveStats s = Aggregate({a, b}, Metric::kSuccessFinal);
  ASSERT_EQ(s.step.size(), 11u);
  // At 100k steps: 1.0 and 0.5 -> mean 0.75, sd 0.3536, sem 0.25.
  EXPECT_NEAR(s.mean[10], 0.75, 1e-9);
  EXPECT_NEAR(s.sem[10], 0.25, 1e-9);
  EXPECT_EQ(s.count[10], 2);
  const CurveStats one = Aggregate({a}, Metric::kReachability);
  EXPECT_NEAR(one.mean[10], 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(one.sem[10], 0.0);
}

TEST(PlotCurves, DrawsEachCurveWhereTheDataSays) {
  CurveGroup rising{"rising", {ReadEvalCsv(WriteCsv("r.csv", LinearCsv(1.0)))}};
  CurveGroup flat{"half", {ReadEvalCsv(WriteCsv("h.csv", LinearCsv(0.5)))}};
  PlotLayout layout;
  const Image image = PlotCurves({rising, flat}, PlotOptions{}, &layout);
  ASSERT_EQ(image.width, 1100);
  ASSERT_EQ(image.height, 440);
  ASSERT_EQ(layout.panels.size(), 2u);
  ASSERT_EQ(layout.colors.size(), 2u);
  EXPECT_NE(layout.colors[0], layout.colors[1]);

  // Is a pixel within 2 px of (x, y) close to this colour?
  auto near = [&](const Eigen::Vector2f& p, const Eigen::Vector3i& want) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const int x = static_cast<int>(std::lround(p.x())) + dx;
        const int y = static_cast<int>(std::lround(p.y())) + dy;
        if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
        const auto c = image.Pixel(x, y);
        if (std::abs(c[0] - want.x()) + std::abs(c[1] - want.y()) + std::abs(c[2] - want.z()) <
            40) {
          return true;
        }
      }
    }
    return false;
  };
  const PlotPanel& success = layout.panels[0];
  const PlotPanel& reach = layout.panels[1];
  EXPECT_DOUBLE_EQ(success.y_max, 1.0);
  for (double step : {20000.0, 55000.0, 90000.0}) {
    EXPECT_TRUE(near(success.ToPixel(step, step / 100000.0), layout.colors[0])) << step;
    EXPECT_TRUE(near(success.ToPixel(step, 0.5 * step / 100000.0), layout.colors[1])) << step;
    EXPECT_TRUE(near(reach.ToPixel(step, 1.0 - step / 200000.0), layout.colors[0])) << step;
    EXPECT_TRUE(near(reach.ToPixel(step, 1.0 - 0.5 * step / 200000.0), layout.colors[1])) << step;
    // Nowhere near the data: no curve colour.
    EXPECT_FALSE(near(success.ToPixel(step, step / 100000.0 - 0.3), layout.colors[0])) << step;
  }
}

// The legend: short labels three to a row at a third of the width each (as always); a label
// longer than a third takes what it needs, so no entry runs into the next, and one that would
// pass the right margin starts a row of its own, pushing the panels down.
TEST(PlotCurves, LegendEntriesNeverOverlap) {
  const EvalCurve run = ReadEvalCsv(WriteCsv("l.csv", LinearCsv(1.0)));
  PlotLayout short_layout;
  PlotCurves({{"a", {run}}, {"b", {run}}, {"c", {run}}, {"d", {run}}}, PlotOptions{},
             &short_layout);
  ASSERT_EQ(short_layout.legend.size(), 4u);
  const int third = short_layout.legend[1].x - short_layout.legend[0].x;
  EXPECT_GT(third, 300);  // a third of the 1,100 px picture less its margins
  EXPECT_EQ(short_layout.legend[2].x - short_layout.legend[1].x, third);
  EXPECT_EQ(short_layout.legend[0].y, short_layout.legend[1].y);
  EXPECT_EQ(short_layout.legend[3].x, short_layout.legend[0].x);  // the fourth starts row two
  EXPECT_GT(short_layout.legend[3].y, short_layout.legend[0].y);

  PlotOptions narrow;
  narrow.width = 900;  // make-media's plots
  const std::string long_label = "AntFall brhpo high_gamma=0.96 (2 seeds)";
  PlotLayout layout;
  PlotCurves(
      {{long_label, {run}}, {"AntFall brhpo high_gamma=0", {run}}, {long_label + " again", {run}}},
      narrow, &layout);
  ASSERT_EQ(layout.legend.size(), 3u);
  for (size_t i = 0; i < layout.legend.size(); ++i) {
    EXPECT_LE(layout.legend[i].x + layout.legend[i].width, narrow.width) << i;
    for (size_t j = i + 1; j < layout.legend.size(); ++j) {
      if (layout.legend[i].y != layout.legend[j].y) continue;
      const auto& [a, b] = layout.legend[i].x < layout.legend[j].x
                               ? std::pair(layout.legend[i], layout.legend[j])
                               : std::pair(layout.legend[j], layout.legend[i]);
      EXPECT_LE(a.x + a.width, b.x) << i << " runs into " << j;
    }
  }
  EXPECT_GT(layout.legend[2].y, layout.legend[0].y);  // no room left on the first row
  EXPECT_GT(layout.panels[0].top, short_layout.panels[0].top - 1);
}

TEST(PlotCurves, ShadesTheStandardErrorBandOfSeeds) {
  CurveGroup seeds{"brhpo",
                   {ReadEvalCsv(WriteCsv("s1.csv", LinearCsv(1.0))),
                    ReadEvalCsv(WriteCsv("s2.csv", LinearCsv(0.6)))}};
  PlotLayout layout;
  const Image image = PlotCurves({seeds}, PlotOptions{}, &layout);
  const PlotPanel& p = layout.panels[0];
  // At 85k steps (between grid lines): mean 0.68, sem 0.17. Inside the band (not on the line)
  // the background is tinted; outside it stays white.
  const Eigen::Vector2f inside = p.ToPixel(85000.0, 0.68 + 0.10);
  const Eigen::Vector2f outside = p.ToPixel(85000.0, 0.68 + 0.28);
  const auto in = image.Pixel(static_cast<int>(inside.x()), static_cast<int>(inside.y()));
  const auto out = image.Pixel(static_cast<int>(outside.x()), static_cast<int>(outside.y()));
  EXPECT_LT(in[0], 240);
  EXPECT_GT(out[0], 240);
}

// --right final_distance: the right panel plots the mean final distance, its axis sized to the
// data (3.5 in LinearCsv) rather than to R's [0, 1].
TEST(PlotCurves, RightPanelCanShowTheFinalDistance) {
  CurveGroup run{"run", {ReadEvalCsv(WriteCsv("d.csv", LinearCsv(1.0)))}};
  PlotOptions options;
  options.right = Metric::kFinalDistance;
  PlotLayout layout;
  const Image image = PlotCurves({run}, options, &layout);
  ASSERT_EQ(layout.panels.size(), 2u);
  const PlotPanel& right = layout.panels[1];
  EXPECT_EQ(right.metric, Metric::kFinalDistance);
  EXPECT_GE(right.y_max, 3.5);
  EXPECT_LE(right.y_max, 5.0);
  const Eigen::Vector2f p = right.ToPixel(50000.0, 3.5);
  const auto c =
      image.Pixel(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
  const Eigen::Vector3i want = layout.colors[0];
  EXPECT_LT(std::abs(c[0] - want.x()) + std::abs(c[1] - want.y()) + std::abs(c[2] - want.z()), 60);
  options.right = Metric::kSuccess;
  EXPECT_THROW(PlotCurves({run}, options), Error);
}

TEST(PlotCurves, RefusesNothingToPlot) {
  EXPECT_THROW(PlotCurves({}, PlotOptions{}), Error);
  CurveGroup empty{"empty", {EvalCurve{}}};
  EXPECT_THROW(PlotCurves({empty}, PlotOptions{}), Error);
}

// ---- Plots of precomputed aggregates (brhpo report).

// Mean row of the pixels of exactly this colour in the image's x range [x0, x1); -1 if none.
double MeanRowOf(const Image& im, std::array<uint8_t, 3> color, int x0, int x1) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = x0; x < x1; ++x) {
      if (im.Pixel(x, y) == color) {
        sum += y;
        ++n;
      }
    }
  }
  return n > 0 ? sum / n : -1;
}

BandCurve Flat(double center, double half_width, int color) {
  BandCurve c;
  c.label = "flat";
  c.color = color;
  for (int i = 0; i <= 10; ++i) {
    c.step.push_back(10000.0 * i);
    c.center.push_back(center);
    c.lo.push_back(center - half_width);
    c.hi.push_back(center + half_width);
  }
  return c;
}

TEST(PlotBandCurves, PanelsInRowsWithLinesWhereTheDataSays) {
  BandPlotOptions o;
  o.columns = 2;
  // Panel 0: a line at 0.9 (palette 0, blue); panel 1: a line at 0.1 (palette 1, orange);
  // panel 2 wraps to a second row.
  const Image im = PlotBandCurves(
      {{"high", {Flat(0.9, 0.05, 0)}}, {"low", {Flat(0.1, 0.05, 1)}}, {"third", {Flat(0.5, 0, 2)}}},
      o);
  EXPECT_EQ(im.width, 2 * o.panel_width);
  EXPECT_EQ(im.height, 2 * o.panel_height);
  // Away from the legend (the right part of each panel), the lines' rows.
  const double high = MeanRowOf(im, {31, 119, 180}, 200, o.panel_width - 20);
  const double low = MeanRowOf(im, {255, 127, 14}, o.panel_width + 200, 2 * o.panel_width - 20);
  ASSERT_GT(high, 0);
  ASSERT_GT(low, 0);
  EXPECT_LT(high, low - 0.5 * o.panel_height * 0.6);  // 0.9 is far above 0.1
  EXPECT_GT(MeanRowOf(im, {44, 160, 44}, 200, o.panel_width - 20), o.panel_height);  // row 2
}

TEST(PlotBandCurves, ShadesTheBand) {
  BandPlotOptions o;
  const Image im = PlotBandCurves({{"w", {Flat(0.5, 0.25, 0)}}}, o);
  // The band is the palette colour at 22 % over white: (31, 119, 180) -> about (205, 225, 239).
  int band = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 200; x < o.panel_width - 20; ++x) {
      const auto p = im.Pixel(x, y);
      band += std::abs(p[0] - 205) <= 3 && std::abs(p[1] - 225) <= 3 && std::abs(p[2] - 239) <= 3;
    }
  }
  // Half the 0..1 axis (about 100 px) over the 200 px counted, less the grid lines.
  EXPECT_GT(band, 10000);
  const Image none = PlotBandCurves({{"w", {Flat(0.5, 0.0, 0)}}}, o);
  int band0 = 0;
  for (int y = 0; y < none.height; ++y) {
    for (int x = 200; x < o.panel_width - 20; ++x) {
      const auto p = none.Pixel(x, y);
      band0 += std::abs(p[0] - 205) <= 3 && std::abs(p[1] - 225) <= 3 && std::abs(p[2] - 239) <= 3;
    }
  }
  EXPECT_LT(band0, 1000);  // the line's anti-aliased edge only
}

TEST(PlotIntervals, DrawsEachIntervalWhereItLies) {
  IntervalPlotOptions o;
  o.metrics = {"IQM"};
  o.label_width = 100;
  // Row 0: [0.0, 0.2] (blue); row 1: [0.8, 1.0] (orange).
  const Image im = PlotIntervals({{"a", 0, {{0.1, 0.0, 0.2}}}, {"b", 1, {{0.9, 0.8, 1.0}}}}, o);
  EXPECT_EQ(im.width, 100 + o.metric_width + 10);
  // The bars are the colour at 55 % over white; find their columns.
  auto mean_col = [&](std::array<int, 3> c) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < im.height; ++y) {
      for (int x = 0; x < im.width; ++x) {
        const auto p = im.Pixel(x, y);
        if (std::abs(p[0] - c[0]) <= 3 && std::abs(p[1] - c[1]) <= 3 &&
            std::abs(p[2] - c[2]) <= 3) {
          sum += x;
          ++n;
        }
      }
    }
    return n > 0 ? sum / n : -1.0;
  };
  const double a = mean_col({132, 180, 214});  // 0.55 * (31, 119, 180) + 0.45 * 255
  const double b = mean_col({255, 184, 122});  // 0.55 * (255, 127, 14) + 0.45 * 255
  ASSERT_GT(a, 0);
  ASSERT_GT(b, 0);
  const double axis = o.metric_width - 20;  // px from 0 to 1
  EXPECT_NEAR(b - a, 0.8 * axis, 0.06 * axis);
  EXPECT_THROW(PlotIntervals({}, o), Error);
  EXPECT_THROW(PlotIntervals({{"a", 0, {{0.1, 0, 0.2}, {0.1, 0, 0.2}}}}, o), Error);
}

TEST(StackVertically, KeepsEachImage) {
  Image a(4, 2), b(6, 3);
  a.SetPixel(1, 1, {1, 2, 3});
  b.SetPixel(5, 0, {9, 8, 7});
  const Image s = StackVertically({a, b});
  EXPECT_EQ(s.width, 6);
  EXPECT_EQ(s.height, 5);
  EXPECT_EQ(s.Pixel(1, 1), (std::array<uint8_t, 3>{1, 2, 3}));
  EXPECT_EQ(s.Pixel(5, 2), (std::array<uint8_t, 3>{9, 8, 7}));
  EXPECT_EQ(s.Pixel(5, 0), (std::array<uint8_t, 3>{255, 255, 255}));  // beside a: white
}

}  // namespace
}  // namespace brhpo::render
