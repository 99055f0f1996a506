#include "worlds/loader/world_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/error.h"
#include "common/text.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

std::string Point(const Eigen::VectorXd& p) {
  std::string out = "(";
  for (int i = 0; i < p.size(); ++i) out += (i ? ", " : "") + FormatNumber(p[i]);
  return out + ")";
}

std::string Plural(size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

const char* SamplingName(GoalSampling s) {
  switch (s) {
    case GoalSampling::kFreeCells:
      return "uniform over free cells";
    case GoalSampling::kBox:
      return "uniform box minus walls";
    case GoalSampling::kList:
      return "fixed list";
    case GoalSampling::kNormal:
      return "normal";
  }
  return "?";
}

std::string Axes(const BlockSpec& b) {
  return std::string(b.moves_x ? "x" : "") + (b.moves_y ? "y" : "") + (b.moves_z ? "z" : "");
}

std::string Travel(double lo, double hi) {
  if (std::isinf(lo) && std::isinf(hi)) return "unlimited";
  return "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
}

}  // namespace

std::string WorldSummary(const WorldSpec& spec) {
  std::string s = spec.name + ": ";
  const std::string robot = std::filesystem::path(spec.robot.urdf_as_written).filename().string();
  if (spec.kind == WorldKind::kMaze) {
    s += "maze " + std::to_string(spec.grid.rows) + "x" + std::to_string(spec.grid.cols) +
         " cells of " + FormatNumber(spec.cell_size) + " m";
    if (!spec.blocks.empty()) s += ", " + Plural(spec.blocks.size(), "block");
    if (spec.elevation > 0) s += ", elevation " + FormatNumber(spec.elevation) + " m";
  } else {
    s += "arm";
    if (spec.table.present) s += ", table";
    if (spec.puck.present) s += ", puck";
  }
  s += ", robot " + robot + ", goal_dim " + std::to_string(spec.goal_dim) + ", " +
       Plural(spec.eval_goals.points.size(), "eval goal") +
       (spec.eval_goals.pick == EvalPick::kRandom && spec.eval_goals.points.size() > 1 ? " (random)"
                                                                                       : "") +
       ", " + std::to_string(spec.episode_steps) + " steps";
  if (spec.kind == WorldKind::kMaze) {
    s += ", path to eval goals";
    for (size_t i = 0; i < spec.eval_goals.points.size(); ++i) {
      const Eigen::VectorXd& g = spec.eval_goals.points[i];
      const std::vector<Eigen::Vector2d> path = BfsPath(spec, g.head<2>());
      // Cell path to the goal's cell, then the last stretch to the goal point itself.
      const double len = PathLength(path) + (g.head<2>() - path.back()).norm();
      s += (i ? ", " : " ") + FormatNumber(len) + " m";
    }
  }
  return s;
}

int CheckWorlds(const std::vector<std::string>& files_or_names, std::ostream& out,
                std::ostream& err) {
  int bad = 0;
  for (const std::string& f : files_or_names) {
    try {
      const WorldSpec spec = LoadWorldByNameOrPath(f);
      const std::vector<Error> problems = CheckWorldFiles(spec);
      if (problems.empty()) {
        out << (spec.source_file.empty() ? f : spec.source_file) << ": ok: " << WorldSummary(spec)
            << "\n";
      } else {
        for (const Error& e : problems) err << e.what() << "\n";
        ++bad;
      }
    } catch (const Error& e) {
      err << e.what() << "\n";
      ++bad;
    }
  }
  return bad;
}

int ListWorlds(std::ostream& out) {
  int bad = 0;
  for (const std::string& file : ShippedWorldFiles()) {
    const std::string name = std::filesystem::path(file).stem().string();
    char head[64];
    try {
      const WorldSpec spec = LoadWorld(file);
      std::snprintf(head, sizeof(head), "%-14s %-5s ", name.c_str(),
                    spec.kind == WorldKind::kMaze ? "maze" : "arm");
      out << head << spec.description << "\n";
    } catch (const Error& e) {
      std::snprintf(head, sizeof(head), "%-14s %-5s ", name.c_str(), "BAD");
      out << head << e.what() << "\n";
      ++bad;
    }
  }
  return bad;
}

std::string TextPreview(const WorldSpec& spec) {
  std::ostringstream o;
  o << WorldSummary(spec) << "\n";
  if (!spec.description.empty()) o << spec.description << "\n";
  o << "robot: " << spec.robot.urdf << " (offset " << Point(spec.robot.base_offset) << ", yaw "
    << FormatNumber(spec.robot.base_yaw) << ")\n";
  if (spec.kind == WorldKind::kMaze) {
    const MazeGrid& g = spec.grid;
    // Grid with the y of each row on the left and the x of each column listed below.
    o << "\n";
    for (int i = 0; i < g.rows; ++i) {
      char label[32];
      std::snprintf(label, sizeof(label), "y=%7s  ",
                    FormatNumber(CellCenter(spec, {i, 0}).y()).c_str());
      o << label;
      for (int j = 0; j < g.cols; ++j) o << g.SymbolAt(i, j);
      o << "\n";
    }
    o << "x of columns 0.." << g.cols - 1 << ": " << FormatNumber(CellCenter(spec, {0, 0}).x())
      << " to " << FormatNumber(CellCenter(spec, {0, g.cols - 1}).x()) << " step "
      << FormatNumber(spec.cell_size) << "\n";
    o << "legend: # wall (" << FormatNumber(spec.wall_height)
      << " m high), . free, S start, ~ chasm, "
      << "A-Z goal cells or blocks\n\n";
    o << "start: row " << g.start.row << ", column " << g.start.col << " at (0, 0)\n";
    for (const MazeGrid::NamedCell& c : g.goal_cells) {
      o << "goal cell " << c.name << ": row " << c.cell.row << ", column " << c.cell.col
        << ", centre " << Point(CellCenter(spec, c.cell)) << "\n";
    }
    for (const BlockSpec& b : spec.blocks) {
      o << "block " << b.symbol << ": centre " << Point(b.initial_center) << ", half-size "
        << Point(b.half_size) << ", axes " << Axes(b) << ", mass " << FormatNumber(b.mass)
        << " kg, friction " << FormatNumber(b.friction) << ", damping " << FormatNumber(b.damping)
        << " N s/m";
      const char* names[3] = {"x", "y", "z"};
      const bool moves[3] = {b.moves_x, b.moves_y, b.moves_z};
      for (int a = 0; a < 3; ++a) {
        if (moves[a]) o << ", " << names[a] << " " << Travel(b.travel_low[a], b.travel_high[a]);
      }
      o << "\n";
    }
    const std::vector<StaticBox> boxes = StaticBoxes(spec);
    size_t walls = 0;
    for (const StaticBox& b : boxes) walls += b.kind == StaticBox::Kind::kWall ? 1 : 0;
    o << "static boxes: " << walls << " walls, " << boxes.size() - walls << " platforms\n";
  } else {
    if (spec.table.present) {
      o << "table: top z " << FormatNumber(spec.table.top_z) << ", centre "
        << Point(Eigen::VectorXd(spec.table.center)) << ", half-size "
        << Point(Eigen::VectorXd(spec.table.half_size)) << "\n";
    }
    if (spec.puck.present) {
      o << "puck: radius " << FormatNumber(spec.puck.radius) << ", half-height "
        << FormatNumber(spec.puck.half_height) << ", start "
        << Point(Eigen::VectorXd(spec.puck.start_mean)) << " + N(0, "
        << Point(Eigen::VectorXd(spec.puck.start_sigma)) << "^2)\n";
    }
  }
  const GoalSamplingSpec& t = spec.train_goals;
  o << "training goals: " << SamplingName(t.kind);
  if (t.kind == GoalSampling::kBox) o << " " << Point(t.box_low) << " to " << Point(t.box_high);
  if (t.kind == GoalSampling::kList) o << ", " << Plural(t.points.size(), "point");
  if (t.kind == GoalSampling::kNormal)
    o << " mean " << Point(t.mean) << " sigma " << Point(t.sigma);
  if (spec.train_starts == StartSampling::kFreeCells) {
    const size_t floor = static_cast<size_t>(
        std::count_if(spec.grid.kinds.begin(), spec.grid.kinds.end(), IsFloorCell));
    o << "\ntraining starts: any of " << Plural(floor, "floor cell")
      << ", at its centre (evaluation starts at S)";
  }
  o << "\nevaluation goals (" << (spec.eval_goals.pick == EvalPick::kRandom ? "random" : "cycle")
    << "):";
  for (const Eigen::VectorXd& p : spec.eval_goals.points) o << " " << Point(p);
  o << "\nsuccess radius " << FormatNumber(spec.success_radius) << ", reward "
    << (spec.reward == RewardKind::kDense ? "dense" : "sparse") << ", subgoal box "
    << Point(spec.subgoal_low) << " to " << Point(spec.subgoal_high) << ", control period "
    << FormatNumber(spec.control_period) << " s (" << spec.substeps() << " substeps), noise sigma "
    << FormatNumber(spec.noise_sigma) << "\n";
  return o.str();
}

}  // namespace brhpo
