// Top-down maps as a maze author sees them: the picture matches the file (row 0 at the top,
// column 0 at the left), the trajectory lies on the walls' picture, the legend (axes, scale
// bar, outlines, goal numbers, grid labels) is where it says, and walls, floor, outside and
// chasms are told apart. Checked from the pixels, not from Camera::Project alone (which would
// agree with any mirrored camera).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "render/camera.h"
#include "render/map_legend.h"
#include "render/overlay.h"
#include "render/scene_renderer.h"
#include "render/trajectory_video.h"
#include "render/world_scene.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::render {
namespace {

// Start at the top left of the file, goal at the bottom right, and an asymmetric wall: a
// mirror image of this grid (top to bottom or left to right) differs from it everywhere.
constexpr const char* kAsymmetric = R"(cell_size: 4
layout: |
  #######
  #S....#
  #.###.#
  #.#..G#
  #######
train_goals: {sample: box, low: [-2, -2], high: [10, 6]}
)";

WorldSpec Asymmetric() { return LoadWorldFromString(kAsymmetric, "asym.yaml"); }

struct Blob {
  int count = 0;
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();  // px, mean of the pixels
};

template <typename Pred>
Blob Find(const Image& image, Pred pred) {
  Blob b;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto c = image.Pixel(x, y);
      if (pred(int(c[0]), int(c[1]), int(c[2]))) {
        b.centre += Eigen::Vector2f(x + 0.5f, y + 0.5f);
        ++b.count;
      }
    }
  }
  if (b.count > 0) b.centre /= static_cast<float>(b.count);
  return b;
}

bool Yellow(int r, int g, int b) { return r > 180 && g > 150 && b < 90; }  // the start pad
bool Green(int r, int g, int b) { return g > r + 40 && g > b + 40; }       // goal pad, marker
// The lit wall colour (0.6, 0.6, 0.65) * ShadeFactor(+z): the top of a wall seen from above.
bool Wallish(int r, int g, int b) {
  return std::abs(r - 145) <= 5 && std::abs(g - 145) <= 5 && std::abs(b - 157) <= 5;
}

// The grid's area in the picture: the rows and columns holding at least 8 pixels of wall
// colour (the outer walls), so that stray anti-aliased pixels of text or ink do not count.
struct Grid {
  int x0 = 1 << 20, y0 = 1 << 20, x1 = -1, y1 = -1;
};
Grid GridArea(const Image& image) {
  std::vector<int> rows(static_cast<size_t>(image.height), 0);
  std::vector<int> cols(static_cast<size_t>(image.width), 0);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto c = image.Pixel(x, y);
      if (!Wallish(c[0], c[1], c[2])) continue;
      ++rows[static_cast<size_t>(y)];
      ++cols[static_cast<size_t>(x)];
    }
  }
  Grid g;
  for (int y = 0; y < image.height; ++y) {
    if (rows[static_cast<size_t>(y)] < 8) continue;
    g.y0 = std::min(g.y0, y);
    g.y1 = std::max(g.y1, y);
  }
  for (int x = 0; x < image.width; ++x) {
    if (cols[static_cast<size_t>(x)] < 8) continue;
    g.x0 = std::min(g.x0, x);
    g.x1 = std::max(g.x1, x);
  }
  return g;
}

// The legend's ink (axes, scale bar, outlines): near black.
bool Dark(const Image& image, const Eigen::Vector2f& p) {
  const auto c = image.Pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
  return c[0] < 60 && c[1] < 60 && c[2] < 70;
}

// The longest run of dark pixels along a row of the bottom `rows` rows, right half: the scale
// bar, which lies below the grid in the pictures of these tests.
int LongestDarkRunBottomRight(const Image& image, int rows) {
  int best = 0;
  for (int y = image.height - rows; y < image.height; ++y) {
    int run = 0;
    for (int x = image.width / 2; x < image.width; ++x) {
      run = Dark(image, Eigen::Vector2f(x + 0.5f, y + 0.5f)) ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  return best;
}

// The scale bar's expected length in px for a top camera: the round length ScaleBarLength
// picks for the picture's width, times the camera's pixels per metre.
float ExpectedScaleBarPx(const Camera& camera, int width, int height) {
  Eigen::Vector2f a, b;
  EXPECT_TRUE(camera.Project({0, 0, 0}, width, height, &a));
  EXPECT_TRUE(camera.Project({1, 0, 0}, width, height, &b));
  const float per_metre = (b - a).norm();
  return ScaleBarLength(static_cast<float>(width) / per_metre) * per_metre;
}

TEST(MapOrientation, PreviewDrawsTheGridAsWrittenInTheFile) {
  const WorldSpec spec = Asymmetric();
  // Square, so that the caption above the grid and the scale bar below it cover no cell.
  PreviewOptions options;
  options.width = 350;
  options.height = 350;
  const Image image = RenderWorldPreview(spec, options);
  ASSERT_EQ(image.width, 350);

  // Where the file puts each cell: the grid's bounding box split into 7 x 5 cells, row 0 at the
  // top, column 0 at the left. Pixel coordinates only, no camera involved.
  const Grid g = GridArea(image);
  ASSERT_GT(g.x1, g.x0);
  const float cw = static_cast<float>(g.x1 - g.x0 + 1) / spec.grid.cols;
  const float ch = static_cast<float>(g.y1 - g.y0 + 1) / spec.grid.rows;
  EXPECT_NEAR(cw, ch, 1.5f) << "square cells";
  auto cell_centre = [&](int row, int col) {
    return Eigen::Vector2f(g.x0 + (col + 0.5f) * cw, g.y0 + (row + 0.5f) * ch);
  };

  // Every wall cell shows the wall colour, every other cell does not (near its centre, away from
  // the pads and the goal marker).
  for (int i = 0; i < spec.grid.rows; ++i) {
    for (int j = 0; j < spec.grid.cols; ++j) {
      const Eigen::Vector2f p = cell_centre(i, j) + Eigen::Vector2f(0.3f * cw, 0.3f * ch);
      const auto c = image.Pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
      const bool wall = spec.grid.At(i, j) == CellKind::kWall;
      EXPECT_EQ(Wallish(c[0], c[1], c[2]), wall)
          << "row " << i << ", column " << j << " (" << spec.grid.SymbolAt(i, j) << ") shows ("
          << int(c[0]) << "," << int(c[1]) << "," << int(c[2]) << ")";
    }
  }
  // The start pad in cell (1, 1), top left; the goal in cell (3, 5), bottom right.
  const Blob start = Find(image, Yellow);
  const Blob goal = Find(image, Green);
  ASSERT_GT(start.count, 20);
  ASSERT_GT(goal.count, 20);
  EXPECT_LT((start.centre - cell_centre(1, 1)).norm(), 0.25f * cw)
      << start.centre.transpose() << " vs " << cell_centre(1, 1).transpose();
  EXPECT_LT((goal.centre - cell_centre(3, 5)).norm(), 0.25f * cw)
      << goal.centre.transpose() << " vs " << cell_centre(3, 5).transpose();
}

TEST(MapOrientation, TopCameraPutsFileRowZeroAtTheTopAndXToTheRight) {
  Scene scene = WorldPreviewScene(Asymmetric());
  const Camera camera = MakeCamera(CameraKind::kTop, scene, 320, 240);
  Eigen::Vector2f o, down_file, right;
  ASSERT_TRUE(camera.Project({0, 0, 0}, 320, 240, &o));
  ASSERT_TRUE(camera.Project({0, 4, 0}, 320, 240, &down_file));  // one row further down
  ASSERT_TRUE(camera.Project({4, 0, 0}, 320, 240, &right));      // one column to the right
  EXPECT_GT(down_file.y(), o.y() + 10.0f);
  EXPECT_NEAR(down_file.x(), o.x(), 1e-3f);
  EXPECT_GT(right.x(), o.x() + 10.0f);
  EXPECT_NEAR(right.y(), o.y(), 1e-3f);
}

// The trajectory overlay uses the same projection as the walls: a path along the corridor from
// the start to the goal (the breadth-first path over cell centres) starts red on the start
// pad's cell, ends blue on the goal's, and never lies on a wall's pixels.
TEST(MapOrientation, TrajectoryAndSubgoalsLieOnTheCorridorTheyFollow) {
  const WorldSpec spec = Asymmetric();
  Scene scene = WorldPreviewScene(spec);
  const Eigen::Vector2d goal = spec.eval_goals.points.at(0).head<2>();
  const std::vector<Eigen::Vector2d> cells = BfsPath(spec, goal);
  ASSERT_GE(cells.size(), 5u);
  Trajectory t;
  t.task = "asym";
  t.goal_dim = 2;
  for (size_t k = 0; k + 1 < cells.size(); ++k) {
    for (int s = 0; s < 10; ++s) {
      const Eigen::Vector2d p = cells[k] + (cells[k + 1] - cells[k]) * (s / 10.0);
      t.achieved.push_back(p.cast<float>());
    }
  }
  t.achieved.push_back(cells.back().cast<float>());
  SubtaskRecord sub;
  sub.start_step = 0;
  sub.end_step = 10;
  sub.subgoal = cells[1].cast<float>();
  t.subtasks.push_back(sub);

  RenderOptions ro;
  ro.width = 350;
  ro.height = 350;  // the caption stays above the grid
  ro.draw_goal = false;
  SceneRenderer renderer(ro);
  ReplayOptions replay;
  replay.head_without_poses = false;
  const Image plain = [&] {
    Scene s = scene;
    s.visuals.clear();  // walls only, to find them
    for (const SceneVisual& v : scene.visuals) {
      if (v.name.rfind("wall_", 0) == 0) s.visuals.push_back(v);
    }
    return renderer.Render(s, MakeCamera(CameraKind::kTop, s, ro.width, ro.height));
  }();
  const Image image = RenderTrajectoryFrame(renderer, scene, t, -1, replay);
  const Grid g = GridArea(plain);
  const float cw = static_cast<float>(g.x1 - g.x0 + 1) / spec.grid.cols;
  auto cell_centre = [&](int row, int col) {
    return Eigen::Vector2f(g.x0 + (col + 0.5f) * cw, g.y0 + (row + 0.5f) * cw);
  };
  // The reddest fifth of the path runs right from the start along row 1; the bluest fifth
  // runs down column 5 into the goal's cell.
  const Blob red = Find(image, [](int r, int g, int b) { return r > 200 && g < 60 && b < 60; });
  const Blob blue = Find(image, [](int r, int g, int b) { return b > 200 && g < 60 && r < 60; });
  ASSERT_GT(red.count, 5);
  ASSERT_GT(blue.count, 5);
  EXPECT_NEAR(red.centre.y(), cell_centre(1, 1).y(), 0.3f * cw) << red.centre.transpose();
  EXPECT_GT(red.centre.x(), cell_centre(1, 1).x() - 0.3f * cw) << red.centre.transpose();
  EXPECT_LT(red.centre.x(), cell_centre(1, 3).x()) << red.centre.transpose();
  EXPECT_NEAR(blue.centre.x(), cell_centre(1, 5).x(), 0.3f * cw) << blue.centre.transpose();
  EXPECT_GT(blue.centre.y(), cell_centre(2, 5).y() - 0.5f * cw) << blue.centre.transpose();
  EXPECT_LT(blue.centre.y(), cell_centre(3, 5).y() + 0.3f * cw) << blue.centre.transpose();
  // No path pixel (saturated red to blue, green 0) on a wall of the walls-only picture.
  int on_walls = 0, path = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto c = image.Pixel(x, y);
      const bool is_path = c[1] < 40 && c[0] + c[2] > 200;
      if (!is_path) continue;
      ++path;
      const auto w = plain.Pixel(x, y);
      on_walls += Wallish(w[0], w[1], w[2]) ? 1 : 0;
    }
  }
  EXPECT_GT(path, 100);
  EXPECT_EQ(on_walls, 0);
}

// A frame of `brhpo render`'s top camera carries the legend as the episode renderer attaches it
// (ReplayOptions::legend = MakeMapLegend(spec)): dark x and y arrows from the origin (the start),
// the x arrow to the right and the y arrow down, and the scale bar in the bottom-right corner as
// long as its round length. The same frame without the legend has none of that ink. The path
// runs along the bottom corridor, away from the arrows.
TEST(MapOrientation, TrajectoryFramesCarryTheLegendAxesAndScaleBar) {
  const WorldSpec spec = Asymmetric();
  const Scene scene = WorldPreviewScene(spec);
  Trajectory t;
  t.task = "asym";
  t.goal_dim = 2;
  for (int s = 0; s <= 20; ++s) t.achieved.push_back(Eigen::Vector2f(8.0f + 0.2f * s, 8.0f));

  RenderOptions ro;
  ro.width = 350;
  ro.height = 350;  // the caption above the grid, the scale bar below it
  ro.supersample = 1;
  ro.draw_goal = false;
  SceneRenderer renderer(ro);
  ReplayOptions replay;
  const Image plain = RenderTrajectoryFrame(renderer, scene, t, -1, replay);
  replay.legend = std::make_shared<const MapLegend>(MakeMapLegend(spec));
  const Image image = RenderTrajectoryFrame(renderer, scene, t, -1, replay);

  const Camera camera = MakeCamera(CameraKind::kTop, scene, ro.width, ro.height);
  Eigen::Vector2f o, x_tip, y_tip;
  ASSERT_TRUE(camera.Project({0, 0, 0}, ro.width, ro.height, &o));
  ASSERT_TRUE(camera.Project({2.4f, 0, 0}, ro.width, ro.height, &x_tip));  // 0.6 of a 4 m cell
  ASSERT_TRUE(camera.Project({0, 2.4f, 0}, ro.width, ro.height, &y_tip));
  EXPECT_GT(x_tip.x(), o.x() + 10.0f);  // x to the right
  EXPECT_GT(y_tip.y(), o.y() + 10.0f);  // y down the picture, as down the file
  for (float u : {0.35f, 0.6f}) {
    EXPECT_TRUE(Dark(image, o + u * (x_tip - o))) << "x arrow at " << u;
    EXPECT_TRUE(Dark(image, o + u * (y_tip - o))) << "y arrow at " << u;
    EXPECT_FALSE(Dark(plain, o + u * (x_tip - o))) << "x arrow at " << u << " without legend";
    EXPECT_FALSE(Dark(plain, o + u * (y_tip - o))) << "y arrow at " << u << " without legend";
  }
  // Beside the x arrow's shaft: not dark.
  EXPECT_FALSE(Dark(image, o + 0.5f * (x_tip - o) + Eigen::Vector2f(0, 8)));

  // The scale bar, bottom right, below the grid.
  const float bar = ExpectedScaleBarPx(camera, ro.width, ro.height);
  EXPECT_NEAR(LongestDarkRunBottomRight(image, 40), bar, 3.0f);
  EXPECT_LT(LongestDarkRunBottomRight(plain, 40), 10);
}

// Blocks from above (AntPush): the pixel at the block's centre shows the block's orange, lit
// from above, neither the wall's colour nor the floor's.
TEST(MapVisuals, BlocksShowTheirOrangeFromAbove) {
  const WorldSpec spec = LoadWorldByName("AntPush");
  ASSERT_EQ(spec.blocks.size(), 1u);
  PreviewOptions options;
  options.width = 480;
  options.height = 480;
  const Image image = RenderWorldPreview(spec, options);
  const Camera camera = MakeCamera(CameraKind::kTop, WorldPreviewScene(spec), 480, 480);
  const StaticBox block = BlockInitialBox(spec.blocks[0]);
  auto pixel_at = [&](const Eigen::Vector3d& p) {
    Eigen::Vector2f px;
    EXPECT_TRUE(camera.Project(p.cast<float>(), 480, 480, &px));
    return image.Pixel(static_cast<int>(px.x()), static_cast<int>(px.y()));
  };
  const auto c = pixel_at(block.center + Eigen::Vector3d(0, 0, block.half_size.z()));
  // sim/physics MovableBlockSpec's default colour (0.85, 0.55, 0.2), the top face's shading.
  const float shade = ShadeFactor(Eigen::Vector3f::UnitZ());
  const int want[3] = {static_cast<int>(std::lround(0.85f * shade * 255)),
                       static_cast<int>(std::lround(0.55f * shade * 255)),
                       static_cast<int>(std::lround(0.2f * shade * 255))};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c[k], want[k], 6) << "channel " << k << ": (" << int(c[0]) << "," << int(c[1])
                                  << "," << int(c[2]) << ")";
  }
  EXPECT_FALSE(Wallish(c[0], c[1], c[2]));
  // The start cell's floor, away from its pad: a different colour, far from orange.
  const auto ground = pixel_at(Eigen::Vector3d(0.35 * spec.cell_size, 0.35 * spec.cell_size, 0));
  EXPECT_GT(std::abs(int(c[0]) - int(ground[0])) + std::abs(int(c[2]) - int(ground[2])), 100)
      << "floor (" << int(ground[0]) << "," << int(ground[1]) << "," << int(ground[2]) << ")";
}

// An arm world seen from above carries the legend too (`brhpo world preview --camera top`, as
// `brhpo render --camera top` does): the axes at the robot's base, x to the right and y down,
// and the scale bar, here of 0.5 m (the picture is about 2.6 m wide).
TEST(MapLegend, ArmWorldFromAboveHasAxesAtTheBaseAndAScaleBar) {
  const WorldSpec spec = LoadWorldByName("Reacher3D");
  PreviewOptions options;
  options.camera = CameraKind::kTop;
  options.width = 400;
  options.height = 400;
  options.supersample = 1;
  const Image image = RenderWorldPreview(spec, options);
  const Camera camera = MakeCamera(CameraKind::kTop, WorldPreviewScene(spec), 400, 400);
  const Eigen::Vector3f base = spec.robot.base_offset.cast<float>();
  Eigen::Vector2f o, x1, y1;
  ASSERT_TRUE(camera.Project(base, 400, 400, &o));
  ASSERT_TRUE(camera.Project(base + Eigen::Vector3f::UnitX(), 400, 400, &x1));
  ASSERT_TRUE(camera.Project(base + Eigen::Vector3f::UnitY(), 400, 400, &y1));
  const Eigen::Vector2f ex = (x1 - o).normalized(), ey = (y1 - o).normalized();
  EXPECT_GT(ex.x(), 0.99f);  // x to the right
  EXPECT_GT(ey.y(), 0.99f);  // y down
  // Each arrow is at least 24 px long (the renderer's shortest): dark 8 and 16 px out.
  for (float d : {8.0f, 16.0f}) {
    EXPECT_TRUE(Dark(image, o + d * ex)) << "x arrow at " << d << " px";
    EXPECT_TRUE(Dark(image, o + d * ey)) << "y arrow at " << d << " px";
  }
  EXPECT_FALSE(Dark(image, o + 12.0f * ex + 10.0f * ey));  // between the arrows
  const float bar = ExpectedScaleBarPx(camera, 400, 400);
  EXPECT_NEAR(ScaleBarLength(400.0f / (x1 - o).norm()), 0.5f, 1e-6f);
  EXPECT_NEAR(LongestDarkRunBottomRight(image, 20), bar, 3.0f);
}

// A caption wider than the picture is drawn smaller so that it fits: AntMazeSmall's map still
// at 480x480 (the gallery's size), whose caption ran off the right edge. Caption ink (bright
// pixels where the captioned frame differs from the same frame without caption) reaches past
// the middle of the picture but stops before the last 6 columns (the band's margin).
TEST(MapOrientation, WideCaptionFitsInTheMapStill) {
  const WorldSpec spec = LoadWorldByName("AntMazeSmall");
  Scene scene = WorldPreviewScene(spec);
  AddMapVisuals(spec, &scene);
  RenderOptions ro;
  ro.width = 480;
  ro.height = 480;
  ApplyMapStyle(spec, &ro);
  SceneRenderer renderer(ro);
  Trajectory t;
  t.task = "AntMazeSmall";
  t.goal_dim = 2;
  for (int s = 0; s <= 500; ++s) t.achieved.push_back(Eigen::Vector2f(0.004f * s, 0.0f));
  SubtaskRecord sub;
  sub.end_step = 10;
  sub.subgoal = Eigen::Vector2f(1.0f, 0.0f);
  sub.reachability = 0.93f;
  t.subtasks.push_back(sub);
  Overlay overlay = TrajectoryOverlay(t, -1, 0.05f);
  ASSERT_EQ(overlay.caption.at(0), "AntMazeSmall  step 500/500  success no  mean R 0.93");
  overlay.legend = std::make_shared<const MapLegend>(MakeMapLegend(spec));
  const Camera camera = MakeCamera(CameraKind::kTop, scene, ro.width, ro.height);
  const Image image = renderer.Render(scene, camera, &overlay);
  overlay.caption.clear();
  const Image plain = renderer.Render(scene, camera, &overlay);
  int rightmost = -1, ink = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto c = image.Pixel(x, y);
      if (c == plain.Pixel(x, y) || std::min({c[0], c[1], c[2]}) < 150) continue;
      ++ink;
      rightmost = std::max(rightmost, x);
    }
  }
  EXPECT_GT(ink, 200);
  EXPECT_GT(rightmost, image.width / 2);
  EXPECT_LT(rightmost, image.width - 6) << "the caption runs to the right edge";
}

TEST(MapLegend, OutlinesGoalNumbersAndGridLabelsFollowTheGrid) {
  const WorldSpec spec = LoadWorldByName("AntBigMaze");
  MapLegendOptions options;
  options.grid_labels = true;
  const MapLegend legend = MakeMapLegend(spec, options);
  EXPECT_EQ(legend.origin, Eigen::Vector3f(0, 0, 0));
  EXPECT_FLOAT_EQ(legend.axis_length, 4.8f);
  // Every outline runs along a cell boundary at the wall tops, one cell long, with a wall on
  // exactly one side.
  ASSERT_FALSE(legend.outlines.empty());
  for (const MapLegend::Segment& s : legend.outlines) {
    EXPECT_FLOAT_EQ(s.a.z(), 4.0f);
    EXPECT_NEAR((s.b - s.a).norm(), 8.0f, 1e-4f);
    const Eigen::Vector3f mid = 0.5f * (s.a + s.b);
    const Eigen::Vector3f n =
        Eigen::Vector3f(-(s.b - s.a).y(), (s.b - s.a).x(), 0.0f).normalized() * 0.5f;
    auto wall_at = [&](const Eigen::Vector3f& p) {
      const auto cell = CellAt(spec, p.x(), p.y());
      return cell && spec.grid.At(cell->row, cell->col) == CellKind::kWall;
    };
    EXPECT_NE(wall_at(mid + n), wall_at(mid - n)) << mid.transpose();
  }
  ASSERT_EQ(legend.goal_labels.size(), 2u);
  EXPECT_EQ(legend.goal_labels[0].text, "1");
  EXPECT_EQ(legend.goal_labels[1].position, Eigen::Vector3f(66, 0, 0));
  ASSERT_EQ(legend.column_labels.size(), 11u);
  EXPECT_EQ(legend.column_labels.front().text, "-8");
  EXPECT_EQ(legend.column_labels.back().text, "72");
  ASSERT_EQ(legend.row_labels.size(), 5u);
  EXPECT_EQ(legend.row_labels.front().text, "-8");
  EXPECT_EQ(legend.row_labels.back().text, "24");
  // One evaluation goal: no numbers; no grid labels unless asked.
  const MapLegend plain = MakeMapLegend(LoadWorldByName("AntMaze"));
  EXPECT_TRUE(plain.goal_labels.empty());
  EXPECT_TRUE(plain.column_labels.empty());
  // AntFall: chasm rims at the floor (z = 4), wall outlines at the tops (z = 8).
  const MapLegend fall = MakeMapLegend(LoadWorldByName("AntFall"));
  int rims = 0;
  for (const MapLegend::Segment& s : fall.outlines) rims += s.a.z() == 4.0f ? 1 : 0;
  EXPECT_EQ(rims, 4);  // the top and bottom sides of the chasm row's two cells
}

TEST(MapLegend, ScaleBarIsARoundFifthOfThePicture) {
  EXPECT_FLOAT_EQ(ScaleBarLength(88.0f), 10.0f);
  EXPECT_FLOAT_EQ(ScaleBarLength(21.6f), 2.0f);
  EXPECT_FLOAT_EQ(ScaleBarLength(50.0f), 10.0f);
  EXPECT_FLOAT_EQ(ScaleBarLength(30.0f), 5.0f);
  EXPECT_FLOAT_EQ(ScaleBarLength(2.4f), 0.2f);
}

// The legend drawn: the x arrow runs right from the start, the y arrow down; the scale bar in
// the bottom-right corner is as long as its label says; walls carry a dark outline; the
// outside of the grid shows the background, not floor.
TEST(MapLegend, DrawnAxesScaleBarAndOutlinesAreWhereTheySay) {
  const WorldSpec spec = Asymmetric();
  PreviewOptions options;
  options.width = 420;
  options.height = 300;
  options.supersample = 1;
  const Image image = RenderWorldPreview(spec, options);
  Scene scene = WorldPreviewScene(spec);
  const Camera camera = MakeCamera(CameraKind::kTop, scene, 420, 300);
  auto dark = [&](const Eigen::Vector2f& p) {
    const auto c = image.Pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
    return c[0] < 60 && c[1] < 60 && c[2] < 70;
  };
  Eigen::Vector2f o, x_tip, y_tip;
  ASSERT_TRUE(camera.Project({0, 0, 0}, 420, 300, &o));
  ASSERT_TRUE(camera.Project({2.4f, 0, 0}, 420, 300, &x_tip));  // 0.6 of a 4 m cell
  ASSERT_TRUE(camera.Project({0, 2.4f, 0}, 420, 300, &y_tip));
  // Along each arrow's shaft the pixels are dark; beside it (off the shaft) they are not.
  for (float u : {0.35f, 0.6f}) {
    EXPECT_TRUE(dark(o + u * (x_tip - o))) << "x arrow at " << u;
    EXPECT_TRUE(dark(o + u * (y_tip - o))) << "y arrow at " << u;
  }
  EXPECT_GT(y_tip.y(), o.y());  // y points down the picture, as down the file
  EXPECT_FALSE(dark(o + 0.5f * (x_tip - o) + Eigen::Vector2f(0, 8)));

  // The scale bar: the longest dark horizontal run in the bottom 13 rows (below the grid's
  // outline), right half.
  int best = 0;
  for (int y = image.height - 13; y < image.height; ++y) {
    int run = 0;
    for (int x = image.width / 2; x < image.width; ++x) {
      run = dark(Eigen::Vector2f(x + 0.5f, y + 0.5f)) ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  Eigen::Vector2f a, b;
  ASSERT_TRUE(camera.Project({0, 0, 0}, 420, 300, &a));
  ASSERT_TRUE(camera.Project({1, 0, 0}, 420, 300, &b));
  const float per_metre = (b - a).norm();
  const float metres = ScaleBarLength(420.0f / per_metre);
  EXPECT_NEAR(best, metres * per_metre, 3.0f) << metres << " m at " << per_metre << " px/m";

  // Outline: dark ink on the boundary between the top wall row and the free row below it.
  Eigen::Vector2f edge;
  ASSERT_TRUE(camera.Project({8.0f, -2.0f, 2.0f}, 420, 300, &edge));  // top edge of cell (1, 3)
  EXPECT_TRUE(dark(edge)) << edge.transpose();
  // Outside the grid: the background colour (no floor, no grid lines).
  Eigen::Vector2f outside;
  ASSERT_TRUE(camera.Project({-7.0f, 4.0f, 0.0f}, 420, 300, &outside));  // 1 m left of the grid
  RenderOptions defaults;
  const auto c = image.Pixel(static_cast<int>(outside.x()), static_cast<int>(outside.y()));
  EXPECT_NEAR(c[0], std::lround(defaults.background.x() * 255), 3);
  EXPECT_NEAR(c[2], std::lround(defaults.background.z() * 255), 3);
}

// The training-goal box [-2, 10] x [-2, 6] covers the first two free rows' cells and not row 3:
// floor inside it is tinted blue, floor outside it is not. Chasms (AntFall) are dark.
TEST(MapVisuals, TrainingRegionIsShadedAndChasmsAreDark) {
  const WorldSpec spec = Asymmetric();
  PreviewOptions options;
  options.width = 350;
  options.height = 250;
  options.supersample = 1;
  const Image image = RenderWorldPreview(spec, options);
  const Scene scene = WorldPreviewScene(spec);
  const Camera camera = MakeCamera(CameraKind::kTop, scene, 350, 250);
  auto at = [&](float x, float y) {
    Eigen::Vector2f p;
    EXPECT_TRUE(camera.Project({x, y, 0}, 350, 250, &p));
    return image.Pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
  };
  const auto inside = at(9.0f, 1.2f);   // cell (1, 3) area, in the box
  const auto outside = at(9.0f, 9.2f);  // cell (3, 3) area, below the box
  EXPECT_GT(inside[2] - inside[0], outside[2] - outside[0] + 15)
      << "inside (" << int(inside[0]) << "," << int(inside[2]) << ") outside (" << int(outside[0])
      << "," << int(outside[2]) << ")";

  const WorldSpec fall = LoadWorldByName("AntFall");
  const Image fall_image = RenderWorldPreview(fall, options);
  const Scene fall_scene = WorldPreviewScene(fall);
  const Camera fall_camera = MakeCamera(CameraKind::kTop, fall_scene, 350, 250);
  Eigen::Vector2f chasm;
  ASSERT_TRUE(fall_camera.Project({2.0f, 16.0f, 0.0f}, 350, 250, &chasm));  // row 3, column 1
  const auto c = fall_image.Pixel(static_cast<int>(chasm.x()), static_cast<int>(chasm.y()));
  EXPECT_LT(c[0] + c[1] + c[2], 3 * 70) << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
}

}  // namespace
}  // namespace brhpo::render
