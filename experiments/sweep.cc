#include "experiments/sweep.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/text.h"
#include "common/yaml_file.h"

namespace brhpo::experiments {
namespace {

namespace fs = std::filesystem;

using Settings = std::vector<std::pair<std::string, std::string>>;

using Ctx = YamlFile;

// The keys of a mapping, each checked against the allowed ones (a did-you-mean for an unknown
// one) and refused when given twice.
void CheckKeys(const Ctx& ctx, const YAML::Node& map, const std::string& where,
               const std::vector<std::string>& allowed) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) ctx.Fail(it->first, where, "keys must be plain names");
    const std::string key = it->first.Scalar();
    const std::string field = where.empty() ? key : where + "." + key;
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ctx.Fail(it->first, field,
               "unknown key" + DidYouMean(key, allowed) + " (expected one of: " + list + ")");
    }
    if (!seen.insert(key).second) ctx.Fail(it->first, field, "given twice");
  }
}

std::string ReadString(const Ctx& ctx, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar() || node.Scalar().empty()) {
    ctx.Fail(node, field, "expected a non-empty text, got " + DescribeYaml(node));
  }
  return node.Scalar();
}

// A whole number in [lo, hi]; "200k" and "2M" are allowed for step budgets.
int64_t ReadInt(const Ctx& ctx, const YAML::Node& node, const std::string& field, int64_t lo,
                int64_t hi, bool suffixes = false) {
  if (!node.IsScalar()) ctx.Fail(node, field, "expected a whole number, got " + DescribeYaml(node));
  std::string text = node.Scalar();
  int64_t scale = 1;
  if (suffixes && !text.empty() && (text.back() == 'k' || text.back() == 'M')) {
    scale = text.back() == 'k' ? 1000 : 1000000;
    text.pop_back();
  }
  size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    ctx.Fail(node, field, "expected a whole number, got '" + node.Scalar() + "'");
  }
  const long double scaled = static_cast<long double>(v) * scale;
  if (scaled < lo || scaled > hi) {
    ctx.Fail(node, field,
             "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" +
                 node.Scalar() + "'");
  }
  return static_cast<int64_t>(v) * scale;
}

// A list of texts (a single text counts as a list of one).
std::vector<std::string> ReadNames(const Ctx& ctx, const YAML::Node& node,
                                   const std::string& field) {
  std::vector<std::string> out;
  if (node.IsScalar()) {
    out.push_back(ReadString(ctx, node, field));
  } else if (node.IsSequence()) {
    for (const YAML::Node& item : node) out.push_back(ReadString(ctx, item, field));
  } else {
    ctx.Fail(node, field, "expected a name or a list of names, got " + DescribeYaml(node));
  }
  if (out.empty()) ctx.Fail(node, field, "the list is empty");
  return out;
}

// Seeds: a list of whole numbers, or a range "1-5".
std::vector<uint64_t> ReadSeeds(const Ctx& ctx, const YAML::Node& node, const std::string& field) {
  std::vector<uint64_t> seeds;
  const int64_t max = int64_t{1} << 62;
  if (node.IsScalar() && node.Scalar().find('-') != std::string::npos) {
    const std::string text = node.Scalar();
    const size_t dash = text.find('-');
    YAML::Node a(text.substr(0, dash)), b(text.substr(dash + 1));
    int64_t from = 0, to = 0;
    try {
      from = ReadInt(ctx, a, field, 0, max);
      to = ReadInt(ctx, b, field, 0, max);
    } catch (const Error&) {
      ctx.Fail(node, field, "expected a list of seeds or a range like '1-5', got '" + text + "'");
    }
    if (to < from || to - from >= 10000) {
      ctx.Fail(node, field, "the range '" + text + "' must go up, by at most 10000 seeds");
    }
    for (int64_t s = from; s <= to; ++s) seeds.push_back(static_cast<uint64_t>(s));
    return seeds;
  }
  if (node.IsScalar()) {
    seeds.push_back(static_cast<uint64_t>(ReadInt(ctx, node, field, 0, max)));
  } else if (node.IsSequence()) {
    for (const YAML::Node& item : node) {
      const uint64_t s = static_cast<uint64_t>(ReadInt(ctx, item, field, 0, max));
      if (std::find(seeds.begin(), seeds.end(), s) != seeds.end()) {
        ctx.Fail(item, field, "seed " + std::to_string(s) + " is given twice");
      }
      seeds.push_back(s);
    }
  } else {
    ctx.Fail(node, field,
             "expected a list of seeds or a range like '1-5', got " + DescribeYaml(node));
  }
  if (seeds.empty()) ctx.Fail(node, field, "the list is empty");
  return seeds;
}

// A key of `set:` or `grid:` (`field`): a text, given once, and not one of the sweep's
// dimensions.
std::string ReadSettingKey(const Ctx& ctx, const YAML::Node& key_node, const std::string& field,
                           std::set<std::string>* seen) {
  const std::string key = ReadString(ctx, key_node, field);
  if (!seen->insert(key).second) ctx.Fail(key_node, field + "." + key, "given twice");
  if (key == "world" || key == "algo" || key == "seed" || key == "steps") {
    ctx.Fail(key_node, field + "." + key,
             "is a sweep dimension: give it as worlds/algos/seeds/steps, not in " + field);
  }
  return key;
}

// Sets key to value: in place where the key is already there, else at the end.
void SetValue(Settings* settings, const std::string& key, const std::string& value) {
  auto old = std::find_if(settings->begin(), settings->end(),
                          [&key](const auto& kv) { return kv.first == key; });
  if (old != settings->end()) {
    old->second = value;
  } else {
    settings->emplace_back(key, value);
  }
}

// `set:` a mapping of config keys to values; later entries (a world's) replace earlier ones.
void ReadSettings(const Ctx& ctx, const YAML::Node& node, const std::string& field,
                  const SweepChecks& checks, Settings* out) {
  if (!node.IsMap()) {
    ctx.Fail(node, field, "expected a mapping of key: value, got " + DescribeYaml(node));
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = ReadSettingKey(ctx, it->first, field, &seen);
    const std::string value = ReadString(ctx, it->second, field + "." + key);
    if (checks.setting) checks.setting(key, value, ctx.At(it->second, field + "." + key));
    SetValue(out, key, value);
  }
}

// `grid:` key: [values] (each combination is a cell).
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};
void ReadGrid(const Ctx& ctx, const YAML::Node& node, const std::string& field,
              const SweepChecks& checks, std::vector<GridAxis>* axes) {
  if (!node.IsMap()) {
    ctx.Fail(node, field, "expected a mapping of key: [values], got " + DescribeYaml(node));
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = ReadSettingKey(ctx, it->first, field, &seen);
    GridAxis axis{key, {}};
    // A copy: it-> yields a temporary proxy, and a range-for over its member would outlive it.
    const YAML::Node values = it->second;
    if (!values.IsSequence() || values.size() == 0) {
      ctx.Fail(values, field + "." + key,
               "expected a non-empty list of values, got " + DescribeYaml(values));
    }
    for (const YAML::Node& v : values) {
      const std::string value = ReadString(ctx, v, field + "." + key);
      if (std::find(axis.values.begin(), axis.values.end(), value) != axis.values.end()) {
        ctx.Fail(v, field + "." + key, "value '" + value + "' is given twice");
      }
      if (checks.setting) checks.setting(key, value, ctx.At(v, field + "." + key));
      axis.values.push_back(value);
    }
    auto old =
        std::find_if(axes->begin(), axes->end(), [&](const GridAxis& a) { return a.key == key; });
    if (old != axes->end()) {
      *old = axis;
    } else {
      axes->push_back(axis);
    }
  }
}

// A run name's part for a value: characters other than [A-Za-z0-9._+-] become '_'.
std::string NamePart(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '+' || c == '-';
    if (!ok) c = '_';
  }
  return out;
}

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

// What one world entry of the file asks for, with the file's top-level values as defaults.
struct Block {
  int64_t steps = 0;
  std::vector<std::string> algos;
  std::vector<YAML::Node> algo_nodes;
  std::vector<uint64_t> seeds;
  Settings sets;
  std::vector<GridAxis> grid;
};

void ReadBlock(const Ctx& ctx, const YAML::Node& map, const std::string& where,
               const SweepChecks& checks, Block* b) {
  if (map["steps"]) {
    b->steps = ReadInt(ctx, map["steps"], where + "steps", 1, int64_t{1} << 50, true);
  }
  if (map["algos"]) {
    b->algos = ReadNames(ctx, map["algos"], where + "algos");
    b->algo_nodes.clear();
    const YAML::Node& n = map["algos"];
    if (n.IsSequence()) {
      for (const YAML::Node& item : n) b->algo_nodes.push_back(item);
    } else {
      b->algo_nodes.push_back(n);
    }
    std::set<std::string> seen;
    for (size_t i = 0; i < b->algos.size(); ++i) {
      if (!seen.insert(b->algos[i]).second) {
        ctx.Fail(b->algo_nodes[i], where + "algos", "'" + b->algos[i] + "' is given twice");
      }
      if (checks.setting)
        checks.setting("algo", b->algos[i], ctx.At(b->algo_nodes[i], where + "algos"));
    }
  }
  if (map["seeds"]) b->seeds = ReadSeeds(ctx, map["seeds"], where + "seeds");
  if (map["set"]) ReadSettings(ctx, map["set"], where + "set", checks, &b->sets);
  if (map["grid"]) ReadGrid(ctx, map["grid"], where + "grid", checks, &b->grid);
}

// The sweep's name (it names the Slurm job) and its output root.
void ReadNameAndOut(const Ctx& ctx, const YAML::Node& root, const std::string& out_override,
                    Sweep* sweep) {
  sweep->name = root["name"] ? ReadString(ctx, root["name"], "name") : Stem(ctx.file);
  if (sweep->name.empty()) sweep->name = "sweep";
  if (NamePart(sweep->name) != sweep->name) {
    ctx.Fail(root["name"], "name", "use only letters, digits and . _ + - (it names the Slurm job)");
  }
  if (!out_override.empty()) {
    sweep->out = out_override;
  } else if (root["out"]) {
    sweep->out = ReadString(ctx, root["out"], "out");
  } else {
    sweep->out = "runs/" + sweep->name;
  }
}

// Every combination of the grid's values, the first axis slowest ({{}} for no grid).
std::vector<Settings> GridCombinations(const std::vector<GridAxis>& grid) {
  std::vector<Settings> combos{{}};
  for (const GridAxis& axis : grid) {
    std::vector<Settings> next;
    for (const Settings& c : combos) {
      for (const std::string& v : axis.values) {
        Settings s = c;
        s.emplace_back(axis.key, v);
        next.push_back(s);
      }
    }
    combos = next;
  }
  return combos;
}

// One world's cells: every grid combination, then algos, then seeds. A name planned twice (in
// `names`, over the whole file) is refused at the world's node.
void PlanWorldRuns(const Ctx& ctx, const std::string& world, const Block& b,
                   const YAML::Node& world_node, const std::string& where,
                   std::set<std::string>* names, Sweep* sweep) {
  for (const Settings& combo : GridCombinations(b.grid)) {
    for (const std::string& algo : b.algos) {
      for (uint64_t seed : b.seeds) {
        PlannedRun run;
        run.world = world;
        run.algo = algo;
        run.seed = seed;
        run.steps = b.steps;
        run.sets = b.sets;
        std::string name = NamePart(Stem(world)) + "-" + NamePart(algo);
        for (const auto& kv : combo) {
          SetValue(&run.sets, kv.first, kv.second);
          name += "-" + NamePart(kv.first) + "=" + NamePart(kv.second);
        }
        name += "-s" + std::to_string(seed);
        run.name = name;
        run.dir = (fs::path(sweep->out) / name).string();
        if (!names->insert(name).second) {
          ctx.Fail(world_node, where + "world",
                   "run '" + name + "' is planned twice (the same world, algo, settings and seed)");
        }
        sweep->runs.push_back(std::move(run));
      }
    }
  }
}

// Entry `w` of `worlds:`: a name, or a mapping with world: and overrides of the top block.
void ReadWorld(const Ctx& ctx, const YAML::Node& entry, size_t w, const Block& top,
               const SweepChecks& checks, std::set<std::string>* names, Sweep* sweep) {
  Block b = top;
  std::string world;
  // (yaml-cpp nodes are references: assigning one to another would overwrite the file's
  // node, so each is bound once.)
  const YAML::Node world_node = entry.IsMap() ? entry["world"] : entry;
  const std::string where = "worlds[" + std::to_string(w) + "].";
  if (entry.IsScalar()) {
    world = ReadString(ctx, entry, "worlds");
  } else if (entry.IsMap()) {
    CheckKeys(ctx, entry, "worlds[" + std::to_string(w) + "]",
              {"world", "steps", "algos", "seeds", "set", "grid"});
    if (!world_node) ctx.Fail(entry, where + "world", "missing: the world's name or file");
    world = ReadString(ctx, world_node, where + "world");
    ReadBlock(ctx, entry, where, checks, &b);
  } else {
    ctx.Fail(entry, "worlds",
             "expected a world name or a mapping with world:, got " + DescribeYaml(entry));
  }
  if (checks.world) checks.world(world, ctx.At(world_node, where + "world"));
  if (b.steps <= 0) {
    ctx.Fail(entry, where + "steps", "no budget: give steps: here or at the top of the file");
  }
  PlanWorldRuns(ctx, world, b, world_node, where, names, sweep);
}

// `slurm:` what the sbatch script asks for.
void ReadSlurm(const Ctx& ctx, const YAML::Node& s, SlurmOptions* o) {
  if (!s.IsMap()) ctx.Fail(s, "slurm", "expected a mapping, got " + DescribeYaml(s));
  CheckKeys(ctx, s, "slurm",
            {"partition", "account", "time", "mem", "cpus_per_task", "signal_seconds",
             "max_parallel", "extra"});
  if (s["partition"]) o->partition = ReadString(ctx, s["partition"], "slurm.partition");
  if (s["account"]) o->account = ReadString(ctx, s["account"], "slurm.account");
  if (s["time"]) o->time = ReadString(ctx, s["time"], "slurm.time");
  if (s["mem"]) o->mem = ReadString(ctx, s["mem"], "slurm.mem");
  if (s["cpus_per_task"]) {
    o->cpus_per_task =
        static_cast<int>(ReadInt(ctx, s["cpus_per_task"], "slurm.cpus_per_task", 1, 1024));
  }
  if (s["signal_seconds"]) {
    o->signal_seconds =
        static_cast<int>(ReadInt(ctx, s["signal_seconds"], "slurm.signal_seconds", 1, 65535));
  }
  if (s["max_parallel"]) {
    o->max_parallel =
        static_cast<int>(ReadInt(ctx, s["max_parallel"], "slurm.max_parallel", 0, 1000000));
  }
  if (s["extra"]) {
    o->extra = ReadNames(ctx, s["extra"], "slurm.extra");
    for (const std::string& e : o->extra) {
      if (e.rfind("--", 0) != 0) {
        ctx.Fail(s["extra"], "slurm.extra",
                 "each entry is an sbatch option like '--qos=long', got '" + e + "'");
      }
    }
  }
  for (const std::string* text : {&o->partition, &o->account, &o->time, &o->mem}) {
    if (text->find_first_of(" \t\n'\"$`\\") != std::string::npos) {
      ctx.Fail(s, "slurm", "'" + *text + "': no blanks, quotes or $ in Slurm values");
    }
  }
}

Sweep Parse(const Ctx& ctx, const YAML::Node& root, const std::string& out_override,
            const SweepChecks& checks) {
  if (!root.IsMap()) ctx.Fail(root, "", "a sweep file is a mapping (name, out, worlds, ...)");
  CheckKeys(ctx, root, "",
            {"name", "out", "steps", "algos", "seeds", "set", "grid", "worlds", "slurm"});
  Sweep sweep;
  sweep.file = ctx.file;
  ReadNameAndOut(ctx, root, out_override, &sweep);

  // ---- The top-level block: the defaults of every world.
  Block top;
  top.algos = {"brhpo"};
  top.seeds = {1};
  ReadBlock(ctx, root, "", checks, &top);

  // ---- worlds: the cells of each, in order.
  if (!root["worlds"]) ctx.Fail(root, "worlds", "missing: the list of worlds to train on");
  const YAML::Node& worlds = root["worlds"];
  if (!worlds.IsSequence() || worlds.size() == 0) {
    ctx.Fail(worlds, "worlds", "expected a non-empty list of worlds, got " + DescribeYaml(worlds));
  }
  std::set<std::string> names;
  for (size_t w = 0; w < worlds.size(); ++w) {
    ReadWorld(ctx, worlds[w], w, top, checks, &names, &sweep);
  }

  // ---- slurm: what the sbatch script asks for.
  if (root["slurm"]) ReadSlurm(ctx, root["slurm"], &sweep.slurm);
  return sweep;
}

void AddSets(const PlannedRun& run, std::vector<std::string>* args) {
  for (const auto& [k, v] : run.sets) {
    args->push_back("--set");
    args->push_back(k + "=" + v);
  }
}

}  // namespace

std::vector<std::string> PlannedRun::TrainArgs() const {
  std::vector<std::string> args{"train",
                                "--world",
                                world,
                                "--algo",
                                algo,
                                "--seed",
                                std::to_string(seed),
                                "--steps",
                                std::to_string(steps)};
  AddSets(*this, &args);
  args.push_back("--out");
  args.push_back(dir);
  return args;
}

std::vector<std::string> PlannedRun::ResumeArgs() const {
  return {"train", "--resume", dir, "--steps", std::to_string(steps)};
}

Sweep LoadSweepFromString(const std::string& text, const std::string& file_name,
                          const std::string& out_override, const SweepChecks& checks) {
  const Ctx ctx{file_name};
  const YAML::Node root = ctx.Load(text);
  try {
    return Parse(ctx, root, out_override, checks);
  } catch (const YAML::Exception& e) {  // defensive: a yaml-cpp conversion we did not foresee
    ctx.FailAtMark(e.mark, e.msg);
  }
}

Sweep LoadSweep(const std::string& path, const std::string& out_override,
                const SweepChecks& checks) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Location{path, 0, 0, ""}, "cannot read the sweep file");
  std::ostringstream text;
  text << in.rdbuf();
  return LoadSweepFromString(text.str(), path, out_override, checks);
}

}  // namespace brhpo::experiments
