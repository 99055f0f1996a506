#include "worlds/loader/world_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "common/file_util.h"
#include "common/rng.h"
#include "common/text.h"
#include "common/yaml_file.h"
#include "worlds/loader/world_geometry.h"

#ifndef BRHPO_SOURCE_ROOT
#define BRHPO_SOURCE_ROOT ""
#endif

namespace brhpo {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Small text helpers ---------------------------------------------------------------------

std::string PointText(const Eigen::VectorXd& p) {
  std::string out = "(";
  for (int i = 0; i < p.size(); ++i) out += (i ? ", " : "") + FormatNumber(p[i]);
  return out + ")";
}

std::string CellText(CellIndex c) {
  return "row " + std::to_string(c.row) + ", column " + std::to_string(c.col);
}

// A grid character for messages: 'x', ' ' (a space), '\t' (a tab), or byte 0xNN.
std::string CharText(char c) {
  if (c == ' ') return "' ' (a space)";
  if (c == '\t') return "'\\t' (a tab)";
  const unsigned char u = static_cast<unsigned char>(c);
  if (u < 0x20 || u >= 0x7f) {
    char hex[16];
    std::snprintf(hex, sizeof(hex), "byte 0x%02X", u);
    return hex;
  }
  return "'" + std::string(1, c) + "'";
}

std::string JoinQuoted(const std::vector<std::string>& words) {
  std::string out;
  for (size_t i = 0; i < words.size(); ++i) out += (i ? ", " : "") + ("'" + words[i] + "'");
  return out;
}

// ---- Context: the file and how to make located errors -----------------------------------

// The file's located errors (common/yaml_file.h), plus what the world format needs: the base
// folder of relative robot paths and the text's lines for layout positions.
struct Ctx : YamlFile {
  std::string base_dir;            // to resolve relative robot paths
  std::vector<std::string> lines;  // the file's text, for layout positions

  [[noreturn]] void FailAt(int line, int column, const std::string& field,
                           const std::string& message) const {
    throw Error(Location{file, line, column, field}, message);
  }
};

// A mapping whose keys are checked against an allowed list (unknown keys get a did-you-mean,
// duplicates are refused).
class MapReader {
 public:
  MapReader(const Ctx& ctx, const YAML::Node& node, std::string path,
            std::vector<std::string> allowed)
      : node_(node), path_(std::move(path)), allowed_(std::move(allowed)) {
    if (!node.IsMap()) {
      ctx.Fail(node, path_, "expected a mapping of keys, got " + DescribeYaml(node));
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;  // a copy: it-> yields a temporary proxy
      if (!key.IsScalar()) ctx.Fail(key, path_, "keys must be plain words");
      const std::string k = key.Scalar();
      if (std::find(allowed_.begin(), allowed_.end(), k) == allowed_.end()) {
        std::string hint = DidYouMean(k, allowed_);
        if (hint.empty()) hint = " (expected one of " + JoinQuoted(allowed_) + ")";
        ctx.Fail(key, Field(k), "unknown key" + hint);
      }
      if (keys_.count(k)) ctx.Fail(key, Field(k), "duplicate key");
      keys_[k] = key;
      values_[k] = it->second;
    }
  }

  bool Has(const std::string& key) const { return values_.count(key) > 0; }
  const YAML::Node& Get(const std::string& key) const { return values_.at(key); }
  const YAML::Node& Key(const std::string& key) const { return keys_.at(key); }
  std::string Field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> allowed_;
  std::map<std::string, YAML::Node> keys_;
  std::map<std::string, YAML::Node> values_;
};

// ---- Typed values ---------------------------------------------------------------------------

double ParseNumber(const Ctx& ctx, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) ctx.Fail(node, field, "expected a number, got " + DescribeYaml(node));
  const std::string& s = node.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) {
    ctx.Fail(node, field, "expected a number, got '" + s + "'");
  }
  return v;
}

int ParseInt(const Ctx& ctx, const YAML::Node& node, const std::string& field) {
  const double v = ParseNumber(ctx, node, field);
  if (v != std::floor(v) || std::fabs(v) > 2e9) {
    ctx.Fail(node, field, "expected a whole number, got '" + node.Scalar() + "'");
  }
  return static_cast<int>(v);
}

bool ParseBool(const Ctx& ctx, const YAML::Node& node, const std::string& field) {
  if (node.IsScalar() && node.Scalar() == "true") return true;
  if (node.IsScalar() && node.Scalar() == "false") return false;
  ctx.Fail(node, field, "expected true or false, got " + DescribeYaml(node));
}

std::string ParseString(const Ctx& ctx, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) ctx.Fail(node, field, "expected text, got " + DescribeYaml(node));
  return node.Scalar();
}

std::string ParseChoice(const Ctx& ctx, const YAML::Node& node, const std::string& field,
                        const std::vector<std::string>& choices) {
  const std::string s = ParseString(ctx, node, field);
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    ctx.Fail(
        node, field,
        "expected one of " + JoinQuoted(choices) + ", got '" + s + "'" + DidYouMean(s, choices));
  }
  return s;
}

Eigen::VectorXd ParseVector(const Ctx& ctx, const YAML::Node& node, const std::string& field,
                            int n) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    ctx.Fail(
        node, field,
        "expected a list of " + std::to_string(n) + " numbers, got " +
            (node.IsSequence() ? "a list of " + std::to_string(node.size()) : DescribeYaml(node)));
  }
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = ParseNumber(ctx, node[i], field);
  return v;
}

// Range checks: "must be > 0, got -1".
void RequirePositive(const Ctx& ctx, const YAML::Node& node, const std::string& field, double v) {
  if (!(v > 0)) ctx.Fail(node, field, "must be > 0, got " + FormatNumber(v));
}
void RequireNonNegative(const Ctx& ctx, const YAML::Node& node, const std::string& field,
                        double v) {
  if (!(v >= 0)) ctx.Fail(node, field, "must be >= 0, got " + FormatNumber(v));
}

// Positive number with a default.
double OptPositive(const Ctx& ctx, const MapReader& m, const std::string& key, double fallback) {
  if (!m.Has(key)) return fallback;
  const double v = ParseNumber(ctx, m.Get(key), m.Field(key));
  RequirePositive(ctx, m.Get(key), m.Field(key), v);
  return v;
}
double OptNonNegative(const Ctx& ctx, const MapReader& m, const std::string& key, double fallback) {
  if (!m.Has(key)) return fallback;
  const double v = ParseNumber(ctx, m.Get(key), m.Field(key));
  RequireNonNegative(ctx, m.Get(key), m.Field(key), v);
  return v;
}

// ---- Layout ---------------------------------------------------------------------------------

constexpr char kWallChar = '#';
constexpr char kFreeChar = '.';
constexpr char kStartChar = 'S';
constexpr char kChasmChar = '~';

struct LayoutRow {
  std::string text;
  int line = 0;    // 1-based
  int column = 0;  // 1-based column of the row's first character
};

std::string RightTrim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
  return s;
}

// Finds the file position of each row: rows are searched line by line from the layout node's
// own line, so both a block scalar (`layout: |`) and a list of strings work.
std::vector<LayoutRow> ReadLayoutRows(const Ctx& ctx, const YAML::Node& node) {
  std::vector<LayoutRow> rows;
  if (node.IsScalar()) {
    std::istringstream in(node.Scalar());
    std::string line;
    while (std::getline(in, line)) rows.push_back({RightTrim(line), 0, 0});
    while (!rows.empty() && rows.back().text.empty()) rows.pop_back();
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      const YAML::Node& el = node[i];
      LayoutRow row{RightTrim(ParseString(ctx, el, "layout")), 0, 0};
      if (!el.Mark().is_null()) {
        row.line = el.Mark().line + 1;
        row.column = el.Mark().column + 1;
        const size_t l = static_cast<size_t>(el.Mark().line);
        const size_t c = static_cast<size_t>(el.Mark().column);
        if (l < ctx.lines.size() && c < ctx.lines[l].size() &&
            (ctx.lines[l][c] == '"' || ctx.lines[l][c] == '\'')) {
          ++row.column;  // past the opening quote
        }
      }
      rows.push_back(row);
    }
    return rows;
  } else {
    ctx.Fail(node, "layout",
             "expected the grid as a block of text (layout: |), got " + DescribeYaml(node));
  }
  // Locate each row in the file text.
  size_t search = node.Mark().is_null() ? 0 : static_cast<size_t>(node.Mark().line);
  if (search < ctx.lines.size()) {
    const std::string& first = ctx.lines[search];
    const size_t c = static_cast<size_t>(node.Mark().column);
    if (c < first.size() && (first[c] == '|' || first[c] == '>')) ++search;  // block scalar
  }
  for (LayoutRow& row : rows) {
    for (size_t l = search; l < ctx.lines.size(); ++l) {
      const std::string& text = ctx.lines[l];
      const size_t pos = row.text.empty() ? std::string::npos : text.find(row.text);
      const bool blank = row.text.empty() && RightTrim(text).empty();
      if (pos != std::string::npos || blank) {
        row.line = static_cast<int>(l) + 1;
        row.column = blank ? 1 : static_cast<int>(pos) + 1;
        search = l + 1;
        break;
      }
    }
  }
  return rows;
}

// ---- Keys -------------------------------------------------------------------------------------

const std::vector<std::string> kTopKeys = {
    "name",           "description",     "kind",        "layout",
    "cell_size",      "wall_height",     "elevation",   "blocks",
    "robot",          "goal_dim",        "train_goals", "eval_goals",
    "success_radius", "reward",          "subgoal_box", "episode_steps",
    "control_period", "physics_substep", "gravity",     "contacts",
    "noise_sigma",    "fall_height",     "table",       "puck",
    "agent",          "train_starts"};
const std::vector<std::string> kMazeOnlyKeys = {"layout", "cell_size",   "wall_height", "elevation",
                                                "blocks", "fall_height", "train_starts"};
const std::vector<std::string> kArmOnlyKeys = {"table", "puck"};

struct BlockTemplate {
  char symbol = 0;
  int line = 0, column = 0;  // of its key under blocks:
  bool x = false, y = false, z = false;
  double mass = 0.5;
  double friction = 0.1;
  double damping = 0.0;
  double shrink = -1.0;  // < 0: default (0.99 if z else 1)
  // Per axis: explicit [lo, hi], "unlimited", or default (absent).
  std::optional<std::pair<double, double>> travel[3];
  bool travel_given[3] = {false, false, false};
  YAML::Node travel_nodes[3];
  bool used = false;
};

std::map<char, BlockTemplate> ParseBlockTemplates(const Ctx& ctx, const YAML::Node& node) {
  std::map<char, BlockTemplate> out;
  if (!node.IsMap()) ctx.Fail(node, "blocks", "expected a mapping of block letters");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
    const std::string field = "blocks." + key;
    if (key.size() != 1 || key[0] < 'A' || key[0] > 'Z' || key[0] == kStartChar) {
      ctx.Fail(it->first, field,
               "a block is named by one upper-case letter other than 'S', got '" + key + "'");
    }
    if (out.count(key[0])) ctx.Fail(it->first, field, "duplicate key");
    MapReader m(ctx, it->second, field,
                {"axes", "mass", "friction", "damping", "shrink", "travel"});
    BlockTemplate b;
    b.symbol = key[0];
    b.line = it->first.Mark().line + 1;
    b.column = it->first.Mark().column + 1;
    if (!m.Has("axes")) {
      ctx.Fail(it->first, field, "missing key 'axes' (the axes it slides on, e.g. xy)");
    }
    const std::string axes = ParseString(ctx, m.Get("axes"), m.Field("axes"));
    if (axes.empty()) {
      ctx.Fail(m.Get("axes"), m.Field("axes"), "block cannot move: no axis given");
    }
    for (char c : axes) {
      bool* flag = c == 'x' ? &b.x : c == 'y' ? &b.y : c == 'z' ? &b.z : nullptr;
      if (!flag) {
        ctx.Fail(m.Get("axes"), m.Field("axes"),
                 "expected letters from 'x', 'y', 'z', got '" + axes + "'");
      }
      if (*flag)
        ctx.Fail(m.Get("axes"), m.Field("axes"),
                 "axis '" + std::string(1, c) + "' given twice in '" + axes + "'");
      *flag = true;
    }
    b.mass = OptPositive(ctx, m, "mass", b.mass);
    b.friction = OptNonNegative(ctx, m, "friction", b.friction);
    b.damping = OptNonNegative(ctx, m, "damping", b.damping);
    if (m.Has("shrink")) {
      b.shrink = ParseNumber(ctx, m.Get("shrink"), m.Field("shrink"));
      if (!(b.shrink > 0 && b.shrink <= 1)) {
        ctx.Fail(m.Get("shrink"), m.Field("shrink"),
                 "must be in (0, 1], got " + FormatNumber(b.shrink));
      }
    }
    if (m.Has("travel")) {
      MapReader t(ctx, m.Get("travel"), m.Field("travel"), {"x", "y", "z"});
      const char* names[3] = {"x", "y", "z"};
      const bool moves[3] = {b.x, b.y, b.z};
      for (int a = 0; a < 3; ++a) {
        if (!t.Has(names[a])) continue;
        const YAML::Node& v = t.Get(names[a]);
        const std::string f = t.Field(names[a]);
        if (!moves[a]) {
          ctx.Fail(t.Key(names[a]), f,
                   std::string("the block does not move in ") + names[a] + " (axes: " + axes + ")");
        }
        b.travel_given[a] = true;
        b.travel_nodes[a] = v;
        if (v.IsScalar() && v.Scalar() == "unlimited") {
          if (a == 2) ctx.Fail(v, f, "z travel must be limited: [low, high] with low < 0");
          continue;  // travel[a] stays empty = unlimited
        }
        if (!v.IsSequence()) {
          ctx.Fail(v, f, "expected [low, high] in m or 'unlimited', got " + DescribeYaml(v));
        }
        const Eigen::VectorXd lh = ParseVector(ctx, v, f, 2);
        if (!(lh[0] <= 0 && lh[1] >= 0 && lh[0] < lh[1])) {
          ctx.Fail(v, f,
                   "expected low <= 0 <= high and low < high, got [" + FormatNumber(lh[0]) + ", " +
                       FormatNumber(lh[1]) + "]");
        }
        b.travel[a] = std::make_pair(lh[0], lh[1]);
      }
    }
    out[b.symbol] = b;
  }
  return out;
}

// ---- Goals --------------------------------------------------------------------------------

// A goal point: [x, y(, z)] or the letter of a goal cell (its centre; 2-D goals only).
Eigen::VectorXd ParsePoint(const Ctx& ctx, const WorldSpec& spec, const YAML::Node& node,
                           const std::string& field) {
  if (node.IsScalar()) {
    const std::string s = node.Scalar();
    if (spec.kind != WorldKind::kMaze) {
      ctx.Fail(node, field, "expected a point [x, y, z], got '" + s + "'");
    }
    for (const MazeGrid::NamedCell& c : spec.grid.goal_cells) {
      if (s.size() == 1 && s[0] == c.name) {
        if (spec.goal_dim != 2) {
          ctx.Fail(node, field,
                   "a goal cell gives (x, y) only; write [x, y, z] since goal_dim is 3");
        }
        return CellCenter(spec, c.cell);
      }
    }
    std::vector<std::string> names;
    for (const MazeGrid::NamedCell& c : spec.grid.goal_cells) names.emplace_back(1, c.name);
    ctx.Fail(node, field,
             "'" + s + "' is not a goal cell of the layout" +
                 (names.empty() ? std::string(" (the layout has none)")
                                : " (goal cells: " + JoinQuoted(names) + ")"));
  }
  return ParseVector(ctx, node, field, spec.goal_dim);
}

std::vector<Eigen::VectorXd> ParsePointList(const Ctx& ctx, const WorldSpec& spec,
                                            const YAML::Node& node, const std::string& field,
                                            std::vector<YAML::Node>* nodes) {
  if (!node.IsSequence() || node.size() == 0) {
    ctx.Fail(node, field, "expected a non-empty list of points, got " + DescribeYaml(node));
  }
  std::vector<Eigen::VectorXd> points;
  for (size_t i = 0; i < node.size(); ++i) {
    points.push_back(ParsePoint(ctx, spec, node[i], field + "[" + std::to_string(i) + "]"));
    nodes->push_back(node[i]);
  }
  return points;
}

// The goal's (x, y) must be free floor.
void CheckGoalFree(const WorldSpec& spec, const Eigen::VectorXd& g, const Location& where) {
  if (spec.kind != WorldKind::kMaze) return;
  const std::optional<CellIndex> cell = CellAt(spec, g[0], g[1]);
  if (!cell) throw Error(where, "goal " + PointText(g) + " is outside the grid");
  const CellKind k = spec.grid.At(cell->row, cell->col);
  if (k == CellKind::kWall || k == CellKind::kChasm) {
    throw Error(where, "goal " + PointText(g) + " is not in free space (" + CellText(*cell) +
                           " is " + (k == CellKind::kWall ? "a wall" : "a chasm") + ")");
  }
}

// ---- Robot paths ------------------------------------------------------------------------

std::string ResolveRobotPath(const std::string& written, const std::string& base_dir) {
  const fs::path p(written);
  if (p.is_absolute()) return p.lexically_normal().string();
  std::vector<fs::path> candidates;
  if (!base_dir.empty()) candidates.push_back(fs::path(base_dir) / p);
  if (!SourceRoot().empty()) candidates.push_back(fs::path(SourceRoot()) / p);
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::exists(c, ec)) return c.lexically_normal().string();
  }
  // Not there (yet): keep the source-tree candidate (or the world-relative one).
  return candidates.empty() ? written : candidates.back().lexically_normal().string();
}

// ---- The parser -----------------------------------------------------------------------------

// ---- The sections of a world file, in the order Parse reads them ----------------------------

// The grid's cells from `layout` (one start, goal letters once each, block letters declared),
// with the (line, column) of each cell in *cell_pos.
void ParseLayout(const Ctx& ctx, const MapReader& top, std::map<char, BlockTemplate>& templates,
                 WorldSpec& spec, std::vector<std::pair<int, int>>* cell_pos_out) {
  std::vector<std::pair<int, int>>& cell_pos = *cell_pos_out;
  const YAML::Node& layout = top.Get("layout");
  const std::vector<LayoutRow> rows = ReadLayoutRows(ctx, layout);
  auto row_line = [&](const LayoutRow& r) { return r.line ? r.line : ctx.At(layout, "").line; };
  if (rows.empty()) ctx.Fail(layout, "layout", "the grid is empty");
  MazeGrid& grid = spec.grid;
  grid.rows = static_cast<int>(rows.size());
  grid.cols = static_cast<int>(rows[0].text.size());
  bool have_start = false;
  for (int i = 0; i < grid.rows; ++i) {
    const LayoutRow& r = rows[static_cast<size_t>(i)];
    // Characters first (a multi-byte character is reported as such, not as a ragged row).
    for (int j = 0; j < static_cast<int>(r.text.size()); ++j) {
      const char c = r.text[static_cast<size_t>(j)];
      const int line = row_line(r), column = r.column + j;
      cell_pos.emplace_back(line, column);
      CellKind kind;
      if (c == kWallChar) {
        kind = CellKind::kWall;
      } else if (c == kFreeChar) {
        kind = CellKind::kFree;
      } else if (c == kChasmChar) {
        kind = CellKind::kChasm;
      } else if (c == kStartChar) {
        if (have_start) {
          ctx.FailAt(line, column, "layout",
                     "a second start cell 'S' (the first is at " + CellText(grid.start) +
                         "); a world has exactly one");
        }
        have_start = true;
        grid.start = {i, j};
        kind = CellKind::kStart;
      } else if (templates.count(c)) {
        kind = CellKind::kBlock;
        templates[c].used = true;
      } else if (c >= 'A' && c <= 'Z') {
        kind = CellKind::kGoal;
        for (const MazeGrid::NamedCell& g : grid.goal_cells) {
          if (g.name == c) {
            ctx.FailAt(line, column, "layout",
                       std::string("goal cell '") + c + "' appears twice (first at " +
                           CellText(g.cell) + ")");
          }
        }
        grid.goal_cells.push_back({c, {i, j}});
      } else {
        const std::string shown = CharText(c);
        ctx.FailAt(line, column, "layout",
                   "unknown cell character " + shown +
                       " (expected '#' wall, '.' free, 'S' start, '~' chasm, a block letter "
                       "declared under 'blocks', or a goal letter 'A'-'Z')");
      }
      grid.kinds.push_back(kind);
      grid.symbols.push_back(c);
    }
    if (static_cast<int>(r.text.size()) != grid.cols) {
      ctx.FailAt(row_line(r), r.column + static_cast<int>(r.text.size()), "layout",
                 "ragged rows: row " + std::to_string(i) + " has " + std::to_string(r.text.size()) +
                     " cells, row 0 has " + std::to_string(grid.cols));
    }
  }
  if (!have_start) ctx.Fail(layout, "layout", "no start cell 'S'");
  for (const auto& [symbol, t] : templates) {
    if (!t.used) {
      ctx.FailAt(t.line, t.column, std::string("blocks.") + symbol,
                 std::string("block '") + symbol + "' does not appear in the layout");
    }
  }
}

// The elevation (a chasm lifts the floor) and one BlockSpec per block cell, in reading order,
// each checked to be able to move.
void ParseBlocks(const Ctx& ctx, const MapReader& top,
                 const std::map<char, BlockTemplate>& templates,
                 const std::vector<std::pair<int, int>>& cell_pos, WorldSpec& spec) {
  const MazeGrid& grid = spec.grid;
  // Elevation: default S/2 when there is a chasm.
  const bool has_chasm =
      std::find(grid.kinds.begin(), grid.kinds.end(), CellKind::kChasm) != grid.kinds.end();
  spec.elevation = OptNonNegative(ctx, top, "elevation", has_chasm ? 0.5 * spec.cell_size : 0.0);
  if (has_chasm && spec.elevation == 0.0) {
    ctx.Fail(top.Get("elevation"), "elevation",
             "must be > 0 when the layout has a chasm '~', got 0");
  }

  // Blocks: one per block cell, in reading order.
  for (int i = 0; i < grid.rows; ++i) {
    for (int j = 0; j < grid.cols; ++j) {
      if (grid.At(i, j) != CellKind::kBlock) continue;
      const BlockTemplate& t = templates.at(grid.SymbolAt(i, j));
      const std::string field = std::string("blocks.") + t.symbol;
      BlockSpec b;
      b.symbol = t.symbol;
      b.cell = {i, j};
      b.moves_x = t.x;
      b.moves_y = t.y;
      b.moves_z = t.z;
      b.mass = t.mass;
      b.friction = t.friction;
      b.damping = t.damping;
      const double shrink = t.shrink > 0 ? t.shrink : (t.z ? 0.99 : 1.0);
      b.half_size = {0.5 * spec.cell_size * shrink, 0.5 * spec.cell_size * shrink,
                     0.5 * spec.wall_height};
      const Eigen::Vector2d c = CellCenter(spec, b.cell);
      b.initial_center = {c.x(), c.y(), spec.elevation + 0.5 * spec.wall_height};
      if (t.z && spec.elevation == 0.0) {
        ctx.FailAt(t.line, t.column, field,
                   "the block moves in z but the world has no chasm to fall into "
                   "(elevation is 0)");
      }
      const bool moves[3] = {t.x, t.y, t.z};
      for (int a = 0; a < 3; ++a) {
        if (!moves[a]) continue;
        double lo, hi;
        if (t.travel_given[a]) {
          lo = t.travel[a] ? t.travel[a]->first : -kInf;
          hi = t.travel[a] ? t.travel[a]->second : kInf;
        } else if (a == 2) {
          lo = -spec.elevation, hi = 0.0;
        } else if (t.z) {
          lo = -spec.cell_size, hi = spec.cell_size;
        } else {
          lo = -kInf, hi = kInf;
        }
        b.travel_low[a] = lo;
        b.travel_high[a] = hi;
      }
      // A block must be able to slide somewhere: along an x or y axis it moves on, a
      // neighbouring cell in a direction with travel must not be a wall or the grid's edge.
      bool can_move = false;
      for (int a = 0; a < 2 && !can_move; ++a) {
        if (!moves[a]) continue;
        for (int dir = -1; dir <= 1; dir += 2) {
          if ((dir < 0 ? -b.travel_low[a] : b.travel_high[a]) <= 0) continue;
          const CellIndex n = a == 0 ? CellIndex{i, j + dir} : CellIndex{i + dir, j};
          if (grid.InBounds(n.row, n.col) && grid.At(n.row, n.col) != CellKind::kWall) {
            can_move = true;
          }
        }
      }
      if (!can_move) {
        const auto& pos = cell_pos[static_cast<size_t>(i * grid.cols + j)];
        ctx.FailAt(pos.first, pos.second, field,
                   std::string("block '") + t.symbol + "' at " + CellText(b.cell) +
                       " cannot move: " +
                       (!t.x && !t.y ? "it slides only in z and stands on floor"
                                     : "walls or the grid's edge on both sides along every "
                                       "axis it slides on (axes: " +
                                           std::string(t.x ? "x" : "") + (t.y ? "y" : "") +
                                           (t.z ? "z" : "") + ")"));
      }
      spec.blocks.push_back(b);
    }
  }
}

// A maze's grid: cell size, wall height, block kinds, the layout and its blocks. Returns the
// (line, column) of each grid cell, for messages about cells.
std::vector<std::pair<int, int>> ParseGrid(const Ctx& ctx, const YAML::Node& root,
                                           const MapReader& top, WorldSpec& spec) {
  std::vector<std::pair<int, int>> cell_pos;
  std::map<char, BlockTemplate> templates;
  if (!top.Has("layout")) {
    ctx.Fail(root, "layout", "missing key 'layout' (the maze grid; or set kind: arm)");
  }
  spec.cell_size = OptPositive(ctx, top, "cell_size", 8.0);
  // Bullet's float solver is made for bodies of centimetres to metres; a 1 km cell is no maze.
  if (spec.cell_size > 1000.0) {
    ctx.Fail(top.Get("cell_size"), top.Field("cell_size"),
             "cell_size " + FormatNumber(spec.cell_size) + " m is beyond 1000 m");
  }
  spec.wall_height = OptPositive(ctx, top, "wall_height", 0.5 * spec.cell_size);
  if (top.Has("blocks")) templates = ParseBlockTemplates(ctx, top.Get("blocks"));
  ParseLayout(ctx, top, templates, spec, &cell_pos);
  ParseBlocks(ctx, top, templates, cell_pos, spec);
  return cell_pos;
}

// `robot`: the URDF (the ant by default in a maze), its position, yaw, tip frame and efforts.
void ParseRobot(const Ctx& ctx, const YAML::Node& root, const MapReader& top, bool maze,
                WorldSpec& spec) {
  std::string urdf = maze ? "robots/models/ant/ant.urdf" : "";
  // Rebound with reset(): YAML::Node's operator= on a bound node overwrites the node it
  // refers to (here the whole document) instead of rebinding the handle.
  YAML::Node urdf_node = root;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  if (top.Has("robot")) {
    const YAML::Node& r = top.Get("robot");
    if (r.IsScalar()) {
      urdf = r.Scalar();
      urdf_node.reset(r);
    } else {
      MapReader m(ctx, r, "robot", {"urdf", "position", "yaw", "tip", "effort"});
      if (!m.Has("urdf")) ctx.Fail(r, "robot", "missing key 'urdf' (the robot's URDF path)");
      urdf = ParseString(ctx, m.Get("urdf"), "robot.urdf");
      urdf_node.reset(m.Get("urdf"));
      if (m.Has("position")) {
        position = ParseVector(ctx, m.Get("position"), "robot.position", 3);
      }
      if (m.Has("yaw")) spec.robot.base_yaw = ParseNumber(ctx, m.Get("yaw"), "robot.yaw");
      if (m.Has("tip")) {
        if (maze) ctx.Fail(m.Key("tip"), "robot.tip", "only for arm worlds (kind is maze)");
        spec.robot.tip = ParseString(ctx, m.Get("tip"), "robot.tip");
        if (spec.robot.tip.empty()) ctx.Fail(m.Get("tip"), "robot.tip", "the name is empty");
        const Location at = ctx.At(m.Get("tip"), "robot.tip");
        spec.robot.tip_line = at.line;
        spec.robot.tip_column = at.column;
      }
      if (m.Has("effort")) {
        // A number (every actuator's limit) or a map joint -> limit.
        const YAML::Node& e = m.Get("effort");
        auto one = [&](const YAML::Node& node, const std::string& joint, const std::string& field) {
          RobotSpec::EffortOverride o;
          o.joint = joint;
          o.effort = ParseNumber(ctx, node, field);
          if (!(o.effort >= 0.0)) {
            ctx.Fail(node, field, "must be >= 0, got " + FormatNumber(o.effort));
          }
          if (joint.empty() && !(o.effort > 0.0)) {
            ctx.Fail(node, field, "must be > 0 (the limit of every actuator), got 0");
          }
          const Location at = ctx.At(node, field);
          o.line = at.line;
          o.column = at.column;
          spec.robot.effort.push_back(o);
        };
        if (e.IsMap()) {
          for (auto it = e.begin(); it != e.end(); ++it) {
            const YAML::Node key = it->first;
            if (!key.IsScalar()) ctx.Fail(key, "robot.effort", "keys must be joint names");
            for (const auto& prev : spec.robot.effort) {
              if (prev.joint == key.Scalar()) {
                ctx.Fail(key, "robot.effort." + key.Scalar(), "duplicate key");
              }
            }
            one(it->second, key.Scalar(), "robot.effort." + key.Scalar());
          }
        } else {
          one(e, "", "robot.effort");
        }
      }
    }
    if (urdf.empty()) ctx.Fail(urdf_node, "robot.urdf", "the URDF path is empty");
  } else if (!maze) {
    ctx.Fail(root, "robot", "missing key 'robot' (an arm world names its URDF)");
  }
  spec.robot.urdf_as_written = urdf;
  spec.robot.urdf = ResolveRobotPath(urdf, ctx.base_dir);
  const Location where = ctx.At(urdf_node, "robot.urdf");
  spec.robot.line = where.line;
  spec.robot.column = where.column;
  spec.robot.base_offset = position + Eigen::Vector3d(0, 0, spec.elevation);
}

// goal_dim, success radius, reward, subgoal box, episode length, timing, gravity, contacts,
// noise.
void ParseTaskNumbers(const Ctx& ctx, const YAML::Node& root, const MapReader& top, bool maze,
                      WorldSpec& spec) {
  spec.goal_dim = maze ? 2 : 3;
  if (top.Has("goal_dim")) {
    spec.goal_dim = ParseInt(ctx, top.Get("goal_dim"), "goal_dim");
    if (spec.goal_dim != 2 && spec.goal_dim != 3) {
      ctx.Fail(top.Get("goal_dim"), "goal_dim",
               "must be 2 or 3, got " + std::to_string(spec.goal_dim));
    }
  }
  const int d = spec.goal_dim;
  spec.success_radius = OptPositive(ctx, top, "success_radius", maze ? 5.0 : 0.25);
  spec.reward = maze ? RewardKind::kDense : RewardKind::kSparse;
  if (top.Has("reward")) {
    spec.reward = ParseChoice(ctx, top.Get("reward"), "reward", {"dense", "sparse"}) == "dense"
                      ? RewardKind::kDense
                      : RewardKind::kSparse;
  }
  {
    const double half = maze ? 10.0 : 1.0;
    spec.subgoal_low = Eigen::VectorXd::Constant(d, -half);
    spec.subgoal_high = Eigen::VectorXd::Constant(d, half);
    if (top.Has("subgoal_box")) {
      const YAML::Node& b = top.Get("subgoal_box");
      if (b.IsScalar()) {
        const double h = ParseNumber(ctx, b, "subgoal_box");
        RequirePositive(ctx, b, "subgoal_box", h);
        spec.subgoal_low.setConstant(-h);
        spec.subgoal_high.setConstant(h);
      } else {
        MapReader m(ctx, b, "subgoal_box", {"low", "high"});
        if (!m.Has("low") || !m.Has("high")) {
          ctx.Fail(b, "subgoal_box", "expected a half-width or both 'low' and 'high'");
        }
        spec.subgoal_low = ParseVector(ctx, m.Get("low"), "subgoal_box.low", d);
        spec.subgoal_high = ParseVector(ctx, m.Get("high"), "subgoal_box.high", d);
        for (int a = 0; a < d; ++a) {
          if (!(spec.subgoal_low[a] < spec.subgoal_high[a])) {
            ctx.Fail(m.Get("high"), "subgoal_box.high",
                     "must be > low on every axis, got low " + PointText(spec.subgoal_low) +
                         " and high " + PointText(spec.subgoal_high));
          }
        }
      }
    }
  }
  spec.episode_steps = maze ? 500 : 100;
  if (top.Has("episode_steps")) {
    spec.episode_steps = ParseInt(ctx, top.Get("episode_steps"), "episode_steps");
    if (spec.episode_steps < 1) {
      ctx.Fail(top.Get("episode_steps"), "episode_steps",
               "must be >= 1, got " + std::to_string(spec.episode_steps));
    }
  }
  spec.control_period = OptPositive(ctx, top, "control_period", 0.1);
  spec.physics_substep = OptPositive(ctx, top, "physics_substep", 0.01);
  {
    const double ratio = spec.control_period / spec.physics_substep;
    if (ratio < 1.0 - 1e-9 || std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio) {
      const YAML::Node& n = top.Has("physics_substep")  ? top.Get("physics_substep")
                            : top.Has("control_period") ? top.Get("control_period")
                                                        : root;
      ctx.Fail(n, top.Has("physics_substep") ? "physics_substep" : "control_period",
               "control_period " + FormatNumber(spec.control_period) +
                   " s must be a whole multiple of physics_substep " +
                   FormatNumber(spec.physics_substep) + " s");
    }
  }
  if (top.Has("gravity")) spec.gravity = ParseVector(ctx, top.Get("gravity"), "gravity", 3);
  if (top.Has("contacts")) spec.contacts = ParseBool(ctx, top.Get("contacts"), "contacts");
  spec.noise_sigma = OptNonNegative(ctx, top, "noise_sigma", 0.0);
  spec.fall_height = OptPositive(ctx, top, "fall_height", 0.0);
  if (top.Has("fall_height")) {
    const Location at = ctx.At(top.Get("fall_height"), "fall_height");
    spec.fall_height_line = at.line;
    spec.fall_height_column = at.column;
  }
}

// An arm world's table and puck.
void ParseTableAndPuck(const Ctx& ctx, const MapReader& top, bool maze, WorldSpec& spec) {
  if (!maze && top.Has("table")) {
    MapReader m(ctx, top.Get("table"), "table", {"top_z", "center", "half_size", "friction"});
    spec.table.present = true;
    if (m.Has("top_z")) spec.table.top_z = ParseNumber(ctx, m.Get("top_z"), "table.top_z");
    if (m.Has("center")) spec.table.center = ParseVector(ctx, m.Get("center"), "table.center", 2);
    if (m.Has("half_size")) {
      spec.table.half_size = ParseVector(ctx, m.Get("half_size"), "table.half_size", 2);
      for (int a = 0; a < 2; ++a) {
        RequirePositive(ctx, m.Get("half_size"), "table.half_size", spec.table.half_size[a]);
      }
    }
    spec.table.friction = OptNonNegative(ctx, m, "friction", 0.0);
  }
  if (!maze && top.Has("puck")) {
    MapReader m(ctx, top.Get("puck"), "puck",
                {"radius", "half_height", "mass", "friction", "start", "start_sigma"});
    if (!spec.table.present) {
      ctx.Fail(top.Key("puck"), "puck", "a puck needs a table (add 'table:')");
    }
    PuckSpec& p = spec.puck;
    p.present = true;
    p.radius = OptPositive(ctx, m, "radius", 0.05);
    p.half_height = OptPositive(ctx, m, "half_height", 0.05);
    p.mass = OptPositive(ctx, m, "mass", 0.04);
    p.friction = OptNonNegative(ctx, m, "friction", 0.0);
    if (!m.Has("start")) ctx.Fail(top.Get("puck"), "puck", "missing key 'start' ([x, y])");
    p.start_mean = ParseVector(ctx, m.Get("start"), "puck.start", 2);
    if (m.Has("start_sigma")) {
      const YAML::Node& s = m.Get("start_sigma");
      if (s.IsScalar()) {
        p.start_sigma.setConstant(ParseNumber(ctx, s, "puck.start_sigma"));
      } else {
        p.start_sigma = ParseVector(ctx, s, "puck.start_sigma", 2);
      }
      for (int a = 0; a < 2; ++a) RequireNonNegative(ctx, s, "puck.start_sigma", p.start_sigma[a]);
    }
    p.start_z = spec.table.top_z + p.half_height;
  }
}

// `train_starts`: the start cell (the default) or any floor cell. Maze worlds only (checked with
// the other maze-only keys); the start cell is floor, so `free` always has a cell to draw.
void ParseTrainStarts(const Ctx& ctx, const MapReader& top, WorldSpec& spec) {
  if (!top.Has("train_starts")) return;
  const std::string s =
      ParseChoice(ctx, top.Get("train_starts"), "train_starts", {"start", "free"});
  spec.train_starts = s == "free" ? StartSampling::kFreeCells : StartSampling::kStartCell;
}

// `train_goals`: free cells, a box, a list or a normal distribution.
void ParseTrainGoals(const Ctx& ctx, const YAML::Node& root, const MapReader& top, bool maze,
                     WorldSpec& spec) {
  const int d = spec.goal_dim;
  std::vector<YAML::Node> train_nodes;
  {
    GoalSamplingSpec& t = spec.train_goals;
    if (!top.Has("train_goals")) {
      if (!maze) ctx.Fail(root, "train_goals", "missing key 'train_goals' (arm worlds need one)");
      t.kind = GoalSampling::kFreeCells;
      if (d == 3) {
        ctx.Fail(root, "train_goals",
                 "missing key 'train_goals' (3-D goals need 'sample: free' with 'z', a box or "
                 "a list)");
      }
    } else {
      const YAML::Node& n = top.Get("train_goals");
      if (n.IsScalar()) {
        ParseChoice(ctx, n, "train_goals", {"free"});
        t.kind = GoalSampling::kFreeCells;
        if (!maze) ctx.Fail(n, "train_goals", "'free' needs a maze grid");
        if (d == 3) ctx.Fail(n, "train_goals", "3-D goals need 'z' with 'sample: free'");
      } else {
        MapReader m(ctx, n, "train_goals",
                    {"sample", "low", "high", "points", "mean", "sigma", "z"});
        if (!m.Has("sample")) {
          ctx.Fail(n, "train_goals", "missing key 'sample' (free, box, list or normal)");
        }
        const std::string kind = ParseChoice(ctx, m.Get("sample"), "train_goals.sample",
                                             {"free", "box", "list", "normal"});
        // Keys that do not belong to the chosen kind.
        const std::map<std::string, std::vector<std::string>> keys_of = {
            {"free", {"z"}},
            {"box", {"low", "high"}},
            {"list", {"points"}},
            {"normal", {"mean", "sigma"}}};
        for (const std::string k : {"low", "high", "points", "mean", "sigma", "z"}) {
          const auto& ok = keys_of.at(kind);
          if (m.Has(k) && std::find(ok.begin(), ok.end(), k) == ok.end()) {
            ctx.Fail(m.Key(k), m.Field(k), "not used with 'sample: " + kind + "'");
          }
        }
        auto need = [&](const std::string& k) {
          if (!m.Has(k)) ctx.Fail(n, "train_goals", "'sample: " + kind + "' needs '" + k + "'");
        };
        if (kind == "free") {
          t.kind = GoalSampling::kFreeCells;
          if (!maze) ctx.Fail(m.Get("sample"), "train_goals.sample", "'free' needs a maze grid");
          if (d == 3) {
            need("z");
            t.z = ParseNumber(ctx, m.Get("z"), "train_goals.z");
          } else if (m.Has("z")) {
            ctx.Fail(m.Key("z"), "train_goals.z", "only for 3-D goals (goal_dim is 2)");
          }
        } else if (kind == "box") {
          t.kind = GoalSampling::kBox;
          need("low");
          need("high");
          t.box_low = ParseVector(ctx, m.Get("low"), "train_goals.low", d);
          t.box_high = ParseVector(ctx, m.Get("high"), "train_goals.high", d);
          for (int a = 0; a < d; ++a) {
            if (!(t.box_low[a] < t.box_high[a])) {
              ctx.Fail(m.Get("high"), "train_goals.high",
                       "must be > low on every axis, got low " + PointText(t.box_low) +
                           " and high " + PointText(t.box_high));
            }
          }
          if (maze) {
            // The box must overlap some free cell with positive area.
            bool overlap = false;
            for (int i = 0; i < spec.grid.rows && !overlap; ++i) {
              for (int j = 0; j < spec.grid.cols && !overlap; ++j) {
                const CellKind k = spec.grid.At(i, j);
                if (k == CellKind::kWall || k == CellKind::kChasm) continue;
                const Eigen::Vector2d c = CellCenter(spec, {i, j});
                const double h = spec.cell_size / 2;
                overlap = c.x() + h > t.box_low[0] && c.x() - h < t.box_high[0] &&
                          c.y() + h > t.box_low[1] && c.y() - h < t.box_high[1];
              }
            }
            if (!overlap) {
              ctx.Fail(n, "train_goals",
                       "the box " + PointText(t.box_low) + " to " + PointText(t.box_high) +
                           " holds no free space");
            }
          }
        } else if (kind == "list") {
          t.kind = GoalSampling::kList;
          need("points");
          t.points = ParsePointList(ctx, spec, m.Get("points"), "train_goals.points", &train_nodes);
        } else {
          t.kind = GoalSampling::kNormal;
          need("mean");
          need("sigma");
          t.mean = ParseVector(ctx, m.Get("mean"), "train_goals.mean", d);
          const YAML::Node& s = m.Get("sigma");
          t.sigma = s.IsScalar()
                        ? Eigen::VectorXd::Constant(d, ParseNumber(ctx, s, "train_goals.sigma"))
                        : ParseVector(ctx, s, "train_goals.sigma", d);
          for (int a = 0; a < d; ++a) RequireNonNegative(ctx, s, "train_goals.sigma", t.sigma[a]);
        }
      }
    }
    for (size_t i = 0; i < t.points.size(); ++i) {
      CheckGoalFree(spec, t.points[i],
                    ctx.At(train_nodes[i], "train_goals.points[" + std::to_string(i) + "]"));
    }
  }
}

// `eval_goals` (or the layout's goal letters): each in free space and reachable from the start.
void ParseEvalGoals(const Ctx& ctx, const YAML::Node& root, const MapReader& top, bool maze,
                    const std::vector<std::pair<int, int>>& cell_pos, WorldSpec& spec) {
  const int d = spec.goal_dim;
  std::vector<YAML::Node> eval_nodes;
  std::vector<Location> eval_locs;  // where each eval goal was written, with its field
  {
    EvalGoalsSpec& e = spec.eval_goals;
    std::string prefix = "eval_goals";
    if (!top.Has("eval_goals")) {
      if (!maze || spec.grid.goal_cells.empty() || d != 2) {
        ctx.Fail(root, "eval_goals",
                 std::string("missing key 'eval_goals'") +
                     (maze && d == 2 ? " (or mark goal cells 'A'-'Z' in the layout)" : ""));
      }
      // The goal cells' centres, located at their letters in the layout.
      for (const MazeGrid::NamedCell& c : spec.grid.goal_cells) {
        e.points.push_back(CellCenter(spec, c.cell));
        const auto& pos = cell_pos[static_cast<size_t>(c.cell.row * spec.grid.cols + c.cell.col)];
        eval_locs.push_back({ctx.file, pos.first, pos.second, "layout"});
      }
    } else {
      const YAML::Node& n = top.Get("eval_goals");
      if (n.IsSequence()) {
        e.points = ParsePointList(ctx, spec, n, "eval_goals", &eval_nodes);
      } else {
        MapReader m(ctx, n, "eval_goals", {"points", "pick", "draw", "seed"});
        if (m.Has("pick")) {
          e.pick =
              ParseChoice(ctx, m.Get("pick"), "eval_goals.pick", {"cycle", "random"}) == "random"
                  ? EvalPick::kRandom
                  : EvalPick::kCycle;
        }
        if (m.Has("points") == m.Has("draw")) {
          ctx.Fail(n, "eval_goals", "give either 'points' or 'draw' (with 'seed')");
        }
        if (m.Has("points")) {
          if (m.Has("seed")) ctx.Fail(m.Key("seed"), "eval_goals.seed", "only with 'draw'");
          e.points = ParsePointList(ctx, spec, m.Get("points"), "eval_goals.points", &eval_nodes);
          prefix = "eval_goals.points";
        } else {
          // A fixed list drawn once from the training distribution with a fixed seed.
          const int count = ParseInt(ctx, m.Get("draw"), "eval_goals.draw");
          if (count < 1 || count > 100000) {
            ctx.Fail(m.Get("draw"), "eval_goals.draw",
                     "must be in [1, 100000], got " + std::to_string(count));
          }
          if (!m.Has("seed")) ctx.Fail(n, "eval_goals", "'draw' needs 'seed'");
          const int seed = ParseInt(ctx, m.Get("seed"), "eval_goals.seed");
          if (seed < 0) ctx.Fail(m.Get("seed"), "eval_goals.seed", "must be >= 0");
          Rng rng(static_cast<uint64_t>(seed));
          for (int i = 0; i < count; ++i) {
            e.points.push_back(SampleTrainingGoal(spec, rng));
            eval_nodes.push_back(m.Get("draw"));
          }
        }
      }
    }
    for (size_t i = 0; i < eval_nodes.size(); ++i) {
      eval_locs.push_back(ctx.At(eval_nodes[i], prefix + "[" + std::to_string(i) + "]"));
    }
    for (size_t i = 0; i < e.points.size(); ++i) {
      CheckGoalFree(spec, e.points[i], eval_locs[i]);
      // A free path (breadth-first search over cells) from the start to every eval goal.
      if (maze && BfsPath(spec, e.points[i].head<2>()).empty()) {
        throw Error(eval_locs[i], "no free path from the start cell to goal " +
                                      PointText(e.points[i]) +
                                      " (breadth-first search over cells)");
      }
    }
  }
}

// `agent`: the world's defaults for the trainer (AgentDefaults).
void ParseAgentDefaults(const Ctx& ctx, const MapReader& top, WorldSpec& spec) {
  if (top.Has("agent")) {
    MapReader m(ctx, top.Get("agent"), "agent",
                {"k", "lambda1", "lambda2", "high_auto_entropy", "start_steps", "eval_every"});
    AgentDefaults& a = spec.agent;
    if (m.Has("k")) {
      a.k = ParseInt(ctx, m.Get("k"), "agent.k");
      if (*a.k < 1) ctx.Fail(m.Get("k"), "agent.k", "must be >= 1, got " + std::to_string(*a.k));
    }
    if (m.Has("lambda1")) a.lambda1 = OptNonNegative(ctx, m, "lambda1", 0.0);
    if (m.Has("lambda2")) a.lambda2 = OptNonNegative(ctx, m, "lambda2", 0.0);
    if (m.Has("high_auto_entropy")) {
      a.high_auto_entropy = ParseBool(ctx, m.Get("high_auto_entropy"), "agent.high_auto_entropy");
    }
    if (m.Has("start_steps")) {
      a.start_steps = ParseInt(ctx, m.Get("start_steps"), "agent.start_steps");
      if (*a.start_steps < 0) {
        ctx.Fail(m.Get("start_steps"), "agent.start_steps",
                 "must be >= 0, got " + std::to_string(*a.start_steps));
      }
    }
    if (m.Has("eval_every")) {
      a.eval_every = ParseInt(ctx, m.Get("eval_every"), "agent.eval_every");
      if (*a.eval_every < 1) {
        ctx.Fail(m.Get("eval_every"), "agent.eval_every",
                 "must be >= 1, got " + std::to_string(*a.eval_every));
      }
    }
  }
}

WorldSpec Parse(const Ctx& ctx, const YAML::Node& root, const std::string& default_name) {
  if (!root.IsDefined() || root.IsNull()) {
    ctx.FailAt(1, 1, "", "the world file is empty (a maze needs at least 'layout')");
  }
  MapReader top(ctx, root, "", kTopKeys);
  WorldSpec spec;
  spec.source_file = ctx.file;
  spec.name = top.Has("name") ? ParseString(ctx, top.Get("name"), "name") : default_name;
  if (spec.name.empty()) spec.name = "world";
  if (top.Has("description")) {
    spec.description = ParseString(ctx, top.Get("description"), "description");
  }

  // Kind, and keys that belong to the other kind.
  if (top.Has("kind")) {
    spec.kind = ParseChoice(ctx, top.Get("kind"), "kind", {"maze", "arm"}) == "arm"
                    ? WorldKind::kArm
                    : WorldKind::kMaze;
  }
  const bool maze = spec.kind == WorldKind::kMaze;
  for (const std::string& k : maze ? kArmOnlyKeys : kMazeOnlyKeys) {
    if (top.Has(k)) {
      ctx.Fail(top.Key(k), k,
               std::string("only for ") + (maze ? "arm" : "maze") + " worlds (kind is " +
                   (maze ? "maze" : "arm") + ")");
    }
  }

  std::vector<std::pair<int, int>> cell_pos;  // (line, column) of each grid cell, mazes only
  if (maze) cell_pos = ParseGrid(ctx, root, top, spec);
  ParseRobot(ctx, root, top, maze, spec);
  ParseTaskNumbers(ctx, root, top, maze, spec);
  ParseTableAndPuck(ctx, top, maze, spec);
  ParseTrainGoals(ctx, root, top, maze, spec);
  ParseTrainStarts(ctx, top, spec);
  ParseEvalGoals(ctx, root, top, maze, cell_pos, spec);
  ParseAgentDefaults(ctx, top, spec);
  return spec;
}

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

std::vector<std::string> ShippedNames() {
  std::vector<std::string> names;
  for (const std::string& f : ShippedWorldFiles()) names.push_back(Stem(f));
  return names;
}

}  // namespace

std::string SourceRoot() { return BRHPO_SOURCE_ROOT; }

WorldSpec LoadWorldFromString(const std::string& text, const std::string& file_name,
                              const std::string& base_dir) {
  const Ctx ctx{{file_name}, base_dir, SplitLines(text)};
  const YAML::Node root = ctx.Load(text);
  const std::string stem = file_name.empty() ? "" : Stem(file_name);
  try {
    return Parse(ctx, root, stem);
  } catch (const YAML::Exception& e) {  // defensive: yaml-cpp conversions we did not foresee
    ctx.FailAtMark(e.mark, e.msg);
  }
}

WorldSpec LoadWorld(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Location{path, 0, 0, ""}, "cannot read the world file");
  std::ostringstream text;
  text << in.rdbuf();
  const fs::path parent = fs::path(path).parent_path();
  return LoadWorldFromString(text.str(), path, parent.empty() ? "." : parent.string());
}

std::string WorldsDir() {
  std::vector<std::string> tried;
  auto ok = [&](const fs::path& p) {
    tried.push_back(p.string());
    return IsDir(p);
  };
  if (const char* env = std::getenv("BRHPO_WORLDS_DIR"); env && *env) {
    if (ok(env)) return env;
  }
#ifdef BRHPO_WORLDS_DIR_DEFAULT
  if (ok(BRHPO_WORLDS_DIR_DEFAULT)) return BRHPO_WORLDS_DIR_DEFAULT;
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path dir = exe.parent_path();
    for (const fs::path& p : {dir / ".." / "worlds", dir / ".." / ".." / "worlds",
                              dir / ".." / "share" / "brhpo" / "worlds"}) {
      if (ok(p)) return p.lexically_normal().string();
    }
  }
  std::string list;
  for (const std::string& t : tried) list += (list.empty() ? "" : ", ") + t;
  throw Error("cannot find the shipped worlds folder (set BRHPO_WORLDS_DIR); tried: " + list);
}

std::vector<std::string> ShippedWorldFiles() {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(WorldsDir())) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end(),
            [](const std::string& a, const std::string& b) { return Stem(a) < Stem(b); });
  return files;
}

WorldSpec LoadWorldByName(const std::string& name) {
  const std::vector<std::string> names = ShippedNames();
  for (const std::string& n : names) {
    if (n == name) return LoadWorld((fs::path(WorldsDir()) / (name + ".yaml")).string());
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error("no shipped world named '" + name + "'" + DidYouMean(name, names) +
              "; shipped worlds: " + list);
}

WorldSpec LoadWorldByNameOrPath(const std::string& name_or_path) {
  std::error_code ec;
  const fs::path p(name_or_path);
  if (fs::is_regular_file(p, ec) || p.extension() == ".yaml" || p.extension() == ".yml") {
    return LoadWorld(name_or_path);
  }
  return LoadWorldByName(name_or_path);
}

std::vector<Error> CheckWorldFiles(const WorldSpec& spec) {
  std::vector<Error> errors;
  std::error_code ec;
  if (!fs::is_regular_file(spec.robot.urdf, ec)) {
    errors.emplace_back(
        Location{spec.source_file, spec.robot.line, spec.robot.column, "robot.urdf"},
        "robot file not found: '" + spec.robot.urdf_as_written + "' (resolved to '" +
            spec.robot.urdf + "')");
  }
  return errors;
}

std::vector<std::pair<std::string, std::string>> AgentDefaults::Assignments() const {
  std::vector<std::pair<std::string, std::string>> out;
  // Reals as the float the agent holds, in nine digits (which read back to that float).
  const auto real = [](double v) { return FormatNumber(static_cast<float>(v), 9); };
  if (k) out.emplace_back("k", std::to_string(*k));
  if (lambda1) out.emplace_back("lambda1", real(*lambda1));
  if (lambda2) out.emplace_back("lambda2", real(*lambda2));
  if (high_auto_entropy)
    out.emplace_back("high_auto_entropy", *high_auto_entropy ? "true" : "false");
  if (start_steps) out.emplace_back("start_steps", std::to_string(*start_steps));
  if (eval_every) out.emplace_back("eval_every", std::to_string(*eval_every));
  return out;
}

}  // namespace brhpo
