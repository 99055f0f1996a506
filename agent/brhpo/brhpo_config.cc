#include "agent/brhpo/brhpo_config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/text.h"

namespace brhpo {
namespace {

const std::vector<std::pair<Algo, std::string>>& AlgoNames() {
  static const std::vector<std::pair<Algo, std::string>> names = {
      {Algo::kBrhpo, "brhpo"},     {Algo::kVanilla, "vanilla"}, {Algo::kNoReg, "noreg"},
      {Algo::kNoBonus, "nobonus"}, {Algo::kSac, "sac"},         {Algo::kReleased, "released"}};
  return names;
}

// ---- Value parsing: the whole text must parse ----

[[noreturn]] void BadValue(const Location& where, const std::string& value,
                           const std::string& expected) {
  throw Error(where, "'" + value + "' is not " + expected);
}

int64_t ParseInt(const Location& where, const std::string& value, int64_t min_value) {
  int64_t v = 0;
  const char* end = value.data() + value.size();
  auto [ptr, ec] = std::from_chars(value.data(), end, v);
  if (ec != std::errc() || ptr != end) {
    // Accept integral scientific notation such as 3e6.
    double d = 0;
    auto [p2, e2] = std::from_chars(value.data(), end, d);
    if (e2 != std::errc() || p2 != end || d != std::floor(d) || std::abs(d) > 9e18) {
      BadValue(where, value, "an integer");
    }
    v = static_cast<int64_t>(d);
  }
  if (v < min_value) {
    throw Error(where, "must be >= " + std::to_string(min_value) + ", got " + value);
  }
  return v;
}

float ParseFloat(const Location& where, const std::string& value, float min_value) {
  float v = 0;
  const char* end = value.data() + value.size();
  auto [ptr, ec] = std::from_chars(value.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) BadValue(where, value, "a number");
  if (v < min_value) {
    std::ostringstream m;
    m << "must be >= " << min_value << ", got " << value;
    throw Error(where, m.str());
  }
  return v;
}

bool ParseBool(const Location& where, const std::string& value) {
  if (value == "true" || value == "1" || value == "on" || value == "yes") return true;
  if (value == "false" || value == "0" || value == "off" || value == "no") return false;
  BadValue(where, value, "a boolean (true or false)");
}

std::string FloatText(float v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);  // shortest round-trip form
  return std::string(buf, ptr);
}

// ---- The key table ----

struct Key {
  std::string name;
  std::function<std::string(const BrhpoConfig&)> get;
  std::function<void(BrhpoConfig*, const std::string&, const Location&)> set;
};

Key IntKey(const std::string& name, int BrhpoConfig::*member, int64_t min_value) {
  return {name, [member](const BrhpoConfig& c) { return std::to_string(c.*member); },
          [member, min_value](BrhpoConfig* c, const std::string& v, const Location& w) {
            const int64_t x = ParseInt(w, v, min_value);
            if (x > 1000000000) throw Error(w, "is too large: " + v);
            c->*member = static_cast<int>(x);
          }};
}
Key Int64Key(const std::string& name, int64_t BrhpoConfig::*member, int64_t min_value) {
  return {name, [member](const BrhpoConfig& c) { return std::to_string(c.*member); },
          [member, min_value](BrhpoConfig* c, const std::string& v, const Location& w) {
            c->*member = ParseInt(w, v, min_value);
          }};
}
Key FloatKey(const std::string& name, float BrhpoConfig::*member, float min_value) {
  return {name, [member](const BrhpoConfig& c) { return FloatText(c.*member); },
          [member, min_value](BrhpoConfig* c, const std::string& v, const Location& w) {
            c->*member = ParseFloat(w, v, min_value);
          }};
}
Key BoolKey(const std::string& name, bool BrhpoConfig::*member) {
  return {name,
          [member](const BrhpoConfig& c) { return std::string(c.*member ? "true" : "false"); },
          [member](BrhpoConfig* c, const std::string& v, const Location& w) {
            c->*member = ParseBool(w, v);
          }};
}

const std::vector<Key>& Keys() {
  static const std::vector<Key> keys = [] {
    std::vector<Key> k;
    k.push_back({"world", [](const BrhpoConfig& c) { return c.world; },
                 [](BrhpoConfig* c, const std::string& v, const Location& w) {
                   if (v.empty()) throw Error(w, "must not be empty");
                   c->world = v;
                 }});
    k.push_back({"algo", [](const BrhpoConfig& c) { return AlgoName(c.algo); },
                 [](BrhpoConfig* c, const std::string& v, const Location& w) {
                   try {
                     c->algo = ParseAlgo(v);
                   } catch (const Error& e) {
                     throw Error(w, e.message());
                   }
                 }});
    k.push_back({"seed", [](const BrhpoConfig& c) { return std::to_string(c.seed); },
                 [](BrhpoConfig* c, const std::string& v, const Location& w) {
                   c->seed = static_cast<uint64_t>(ParseInt(w, v, 0));
                 }});
    k.push_back(Int64Key("steps", &BrhpoConfig::steps, 1));
    k.push_back({"noise_sigma",
                 [](const BrhpoConfig& c) {
                   return c.noise_sigma < 0 ? std::string("world") : FloatText(c.noise_sigma);
                 },
                 [](BrhpoConfig* c, const std::string& v, const Location& w) {
                   if (v == "world") {
                     c->noise_sigma = -1.0f;
                     return;
                   }
                   try {
                     c->noise_sigma = ParseFloat(w, v, 0.0f);
                   } catch (const Error& e) {
                     throw Error(w, e.message() + " (or 'world': the world file's noise_sigma)");
                   }
                 }});
    k.push_back(IntKey("k", &BrhpoConfig::k, 1));
    k.push_back(FloatKey("lambda1", &BrhpoConfig::lambda1, 0.0f));
    k.push_back(FloatKey("lambda2", &BrhpoConfig::lambda2, 0.0f));
    k.push_back({"distance", [](const BrhpoConfig& c) { return DistanceName(c.distance); },
                 [](BrhpoConfig* c, const std::string& v, const Location& w) {
                   try {
                     c->distance = ParseDistance(v);
                   } catch (const Error& e) {
                     throw Error(w, e.message());
                   }
                 }});
    k.push_back(FloatKey("reachability_eps", &BrhpoConfig::reachability_eps, 0.0f));
    k.push_back(Int64Key("start_steps", &BrhpoConfig::start_steps, 0));
    k.push_back(FloatKey("subgoal_range", &BrhpoConfig::subgoal_range, 0.0f));
    k.push_back(IntKey("high_update_every", &BrhpoConfig::high_update_every, 0));
    k.push_back(IntKey("low_update_every", &BrhpoConfig::low_update_every, 1));
    k.push_back(FloatKey("high_reward_scale", &BrhpoConfig::high_reward_scale, 0.0f));
    k.push_back(FloatKey("low_reward_scale", &BrhpoConfig::low_reward_scale, 0.0f));
    k.push_back(BoolKey("high_normalized", &BrhpoConfig::high_normalized));
    k.push_back(BoolKey("clip_subgoals", &BrhpoConfig::clip_subgoals));
    k.push_back(BoolKey("clip_reach", &BrhpoConfig::clip_reach));
    k.push_back(FloatKey("bonus_r_max", &BrhpoConfig::bonus_r_max, 0.0f));
    k.push_back(FloatKey("reach_floor", &BrhpoConfig::reach_floor, 0.0f));
    k.push_back(BoolKey("observe_achieved", &BrhpoConfig::observe_achieved));
    k.push_back(BoolKey("normalize_obs", &BrhpoConfig::normalize_obs));
    k.push_back(BoolKey("failure_terminal", &BrhpoConfig::failure_terminal));
    k.push_back(IntKey("high_relabel", &BrhpoConfig::high_relabel, 0));
    k.push_back(IntKey("low_relabel", &BrhpoConfig::low_relabel, 0));
    k.push_back(BoolKey("low_goal_relative", &BrhpoConfig::low_goal_relative));
    k.push_back(BoolKey("low_egocentric", &BrhpoConfig::low_egocentric));
    k.push_back(BoolKey("value_cap", &BrhpoConfig::value_cap));
    k.push_back(FloatKey("upright_bonus", &BrhpoConfig::upright_bonus, 0.0f));
    k.push_back(BoolKey("fall_terminal", &BrhpoConfig::fall_terminal));
    k.push_back(IntKey("batch_size", &BrhpoConfig::batch_size, 1));
    k.push_back(Int64Key("high_replay", &BrhpoConfig::high_replay, 1));
    k.push_back(Int64Key("low_replay", &BrhpoConfig::low_replay, 1));
    k.push_back(IntKey("hidden_width", &BrhpoConfig::hidden_width, 1));
    k.push_back(IntKey("hidden_layers", &BrhpoConfig::hidden_layers, 1));
    k.push_back(FloatKey("gamma", &BrhpoConfig::gamma, 0.0f));
    k.push_back(FloatKey("high_gamma", &BrhpoConfig::high_gamma, 0.0f));
    k.push_back(FloatKey("tau", &BrhpoConfig::tau, 0.0f));
    k.push_back(IntKey("target_update_interval", &BrhpoConfig::target_update_interval, 1));
    k.push_back(FloatKey("critic_lr", &BrhpoConfig::critic_lr, 0.0f));
    k.push_back(FloatKey("policy_lr", &BrhpoConfig::policy_lr, 0.0f));
    k.push_back(FloatKey("alpha_lr", &BrhpoConfig::alpha_lr, 0.0f));
    k.push_back(FloatKey("high_alpha", &BrhpoConfig::high_alpha, 0.0f));
    k.push_back(FloatKey("low_alpha", &BrhpoConfig::low_alpha, 0.0f));
    k.push_back(BoolKey("high_auto_entropy", &BrhpoConfig::high_auto_entropy));
    k.push_back(FloatKey("high_target_entropy", &BrhpoConfig::high_target_entropy, -100.0f));
    k.push_back(BoolKey("low_auto_entropy", &BrhpoConfig::low_auto_entropy));
    k.push_back(FloatKey("low_target_entropy", &BrhpoConfig::low_target_entropy, -100.0f));
    k.push_back(IntKey("threads", &BrhpoConfig::threads, 1));
    k.push_back(Int64Key("eval_every", &BrhpoConfig::eval_every, 1));
    k.push_back(IntKey("eval_episodes", &BrhpoConfig::eval_episodes, 0));
    k.push_back(IntKey("record_episodes", &BrhpoConfig::record_episodes, 0));
    k.push_back(Int64Key("checkpoint_every", &BrhpoConfig::checkpoint_every, 0));
    return k;
  }();
  return keys;
}

const Key& FindKey(const std::string& name, const Location& where) {
  for (const Key& k : Keys()) {
    if (k.name == name) return k;
  }
  Location at = where;
  at.field = name;
  throw Error(at, "unknown config key" + DidYouMean(name, ConfigKeys()));
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::string AlgoName(Algo algo) {
  for (const auto& [a, n] : AlgoNames()) {
    if (a == algo) return n;
  }
  return "brhpo";
}

Algo ParseAlgo(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& [a, n] : AlgoNames()) {
    if (n == name) return a;
    names.push_back(n);
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error("unknown algorithm '" + name + "' (expected one of " + list + ")" +
              DidYouMean(name, names));
}

void BrhpoConfig::Validate() const {
  auto fail = [](const std::string& field, const std::string& message) {
    throw Error(Location{"", 0, 0, field}, message);
  };
  if (k < 1) fail("k", "must be >= 1");
  if (lambda1 < 0 || lambda2 < 0) fail(lambda1 < 0 ? "lambda1" : "lambda2", "must be >= 0");
  if (!(gamma >= 0 && gamma <= 1)) fail("gamma", "must be in [0, 1]");
  if (!(high_gamma >= 0 && high_gamma <= 1)) fail("high_gamma", "must be in [0, 1] (0: gamma)");
  if (!(tau > 0 && tau <= 1)) fail("tau", "must be in (0, 1]");
  if (threads != 1 && threads != 2) fail("threads", "must be 1 or 2");
  if (batch_size > low_replay) fail("batch_size", "must not exceed low_replay");
  if (hierarchical() && batch_size > high_replay) fail("batch_size", "must not exceed high_replay");
  if (steps < 1) fail("steps", "must be >= 1");
  if (!(high_reward_scale > 0)) fail("high_reward_scale", "must be > 0");
  if (!(low_reward_scale > 0)) fail("low_reward_scale", "must be > 0");
  if (value_cap && algo == Algo::kReleased) {
    fail("value_cap",
         "cannot be used with algo=released (its coded low reward is positive; set "
         "value_cap=false)");
  }
  if (value_cap && !(gamma < 1)) {
    fail("value_cap", "needs gamma < 1 (set value_cap=false to bootstrap uncapped)");
  }
  if (!(upright_bonus >= 0 && std::isfinite(upright_bonus))) {
    fail("upright_bonus", "must be a finite number >= 0");
  }
  if (fall_terminal && !(upright_bonus > 0)) {
    fail("fall_terminal",
         "needs upright_bonus > 0: with the task's negative rewards alone, ending an episode by "
         "falling would be worth more than going on");
  }
  if (hierarchical() && low_egocentric && !low_goal_relative) {
    fail("low_egocentric",
         "needs low_goal_relative = true (a low level that does not see where it is cannot "
         "find an absolute subgoal)");
  }
}

float BrhpoConfig::EffectiveLambda1() const {
  return (algo == Algo::kBrhpo || algo == Algo::kNoBonus) ? lambda1 : 0.0f;
}

float BrhpoConfig::EffectiveLambda2() const {
  return (algo == Algo::kBrhpo || algo == Algo::kNoReg || algo == Algo::kReleased) ? lambda2 : 0.0f;
}

std::string WorldName(const std::string& world) {
  std::string s = world;
  const size_t slash = s.find_last_of('/');
  if (slash != std::string::npos) s = s.substr(slash + 1);
  const size_t dot = s.find_last_of('.');
  if (dot != std::string::npos && dot > 0) s = s.substr(0, dot);
  return s;
}

std::vector<std::string> ShippedWorldNames() {
  return {"AntMaze",      "AntMazeSmall", "AntBigMaze", "AntPush", "AntFall",
          "HumanoidMaze", "PointMaze",    "Reacher3D",  "Pusher"};
}

bool HasOwnDefaults(const std::string& world) {
  const std::vector<std::string> names = ShippedWorldNames();
  return std::find(names.begin(), names.end(), WorldName(world)) != names.end();
}

BrhpoConfig DefaultConfigFor(const std::string& world) {
  BrhpoConfig c;
  c.world = world;
  const std::string name = HasOwnDefaults(world) ? WorldName(world) : "AntMaze";
  // Paper hyper-parameter table (brhpo.md, "Defaults per task"); the worlds' own `agent:`
  // blocks restate k, lambda1, lambda2 and start_steps and are applied on top by `brhpo train`.
  if (name == "AntPush" || name == "AntFall") {
    c.lambda1 = 0.5f;
  } else if (name == "Reacher3D" || name == "Pusher") {
    c.k = 10;
    c.lambda2 = 5.0f;
    c.steps = 500000;
    c.eval_every = 4000;
    c.checkpoint_every = 20000;
  } else if (name == "PointMaze") {
    // The project's quick task (not in the paper).
    c.steps = 200000;
    c.checkpoint_every = 50000;
  } else if (name == "AntMazeSmall") {
    c.steps = 500000;
    c.eval_every = 10000;
    c.checkpoint_every = 50000;
  }
  // The project's defaults for the scales the paper leaves open (agent/brhpo/README.md,
  // "Defaults that depart from the paper", has the run behind each).
  c.high_auto_entropy = true;  // with high_normalized: target entropy -d in [-1, 1] units
  if (name == "PointMaze") {
    // k = 10 and a +-3 m box (the point covers 1-2.7 m in a subtask): with k = 20 and +-5
    // seed 1 never left the wall below the goal in 115,000 steps; with these it solved it
    // from 100,000 (agent/brhpo/README.md). worlds/PointMaze.yaml says k: 10 too.
    c.k = 10;
    c.subgoal_range = 3.0f;
  } else if (name == "AntMazeSmall") {
    c.subgoal_range = 5.0f;  // the S = 4 maze's cells, not the S = 8 box (not yet measured)
    // An egocentric low level. Seeing its own position, the ant's low level learnt to hold
    // still at the goal whatever its subgoal said (`brhpo probe` on seeds 1 and 3 at 1M: a
    // third of the way towards a fixed subgoal 1.25 m off from the goal's states, two thirds
    // from the start's), and evaluation R stayed at 0.71 over seeds 1-3. With the subgoal
    // relative to it and its position hidden, seeds 1-3 solved the maze sooner (first >= 0.5
    // at 275k / 200k / 200k against 325k / 325k / 275k), held 1.00 to 1M and ended at R
    // 0.56 / 0.58 / 0.68 (0.61); at the goal it walks half to three quarters of the way to a fixed
    // subgoal (agent/brhpo/README.md, "Sixteenth sitting"). PointMaze's seeds gained nothing from
    // it.
    c.low_goal_relative = true;
    c.low_egocentric = true;
  }
  // Reacher3D and Pusher keep the world's +-1 m box: with +-0.3 m (the tip covers 0.35-0.5 m in
  // 10 steps) the high level saturated at the faces (70-80 % of subgoals) and the low critic
  // diverged (mean Q +58,000 for rewards <= 0); with the world's box it stays bounded
  // (bench/results/trials/r3-range03-s1, r3-range0).
  // The arms' low-level rewards are tip distances of 0.1-0.5 m, a tenth of the mazes': at the
  // paper's alpha 0.2 the entropy term outweighs them and the low policy stays near uniform
  // (7 joints: 23.5 of at most 25.8 nats after 200k steps, R ~1, success_final 0). At 0.02
  // the same seed reached success_final 0.2 and any-step 0.9 by 50k
  // (bench/results/trials/r3-default-s1, r3-lowalpha002).
  if (name == "Reacher3D" || name == "Pusher") c.low_alpha = 0.02f;
  // The arms observe joint velocities of 10-70 rad/s and two unlimited roll angles that wind
  // up to +-50 rad, against O(1) positions. Raw, every Reacher3D critic overestimated from the
  // first 10,000 steps and diverged (flat SAC at alpha 0.2: Q 1,053 at 30k for rewards <= 0;
  // BrHPO seed 2's high critic: loss 6.9e4 and Q +129 at 160k, success_final 0 to 200k).
  // Normalized, the same seed's critics stayed bounded (high critic loss 518, Q -227 at 160k)
  // and success_final reached 0.9-1.0 at 150-160k (bench/results/trials/r3-sac-a02-norm,
  // r3-norm-s2; agent/brhpo/README.md). Pusher's observation has the same velocities.
  if (name == "Reacher3D" || name == "Pusher") c.normalize_obs = true;
  // The ant's observation has the same kind of scales (joint velocities, an unbounded torso
  // position). Raw, AntMazeSmall seed 2's low critic diverged (loss 65,000, Q +2,960 for
  // rewards <= 0) and success_final stayed 0 from 550k; normalized, the critic stayed bounded
  // (loss 47-56, Q about -500) and the seed scored 1.00 over its last three evaluations at 1M
  // (bench/results/trials/ams-pre-ego-s2 against trials/ams-raw-s2). Every ant world
  // shares the robot and its observation. The humanoid's observation has the ant's layout
  // (torso position and orientation, 17 joint angles, their velocities up to tens of rad/s), so
  // it takes the same normalization; it was not measured raw (bench/README.md, "HumanoidMaze").
  if (name == "AntMazeSmall" || name == "AntMaze" || name == "AntBigMaze" || name == "AntPush" ||
      name == "AntFall" || name == "HumanoidMaze") {
    c.normalize_obs = true;
  }
  // AntFall: a high-level discount of one episode's horizon (25 subtasks of 20 steps; 1 - 1/25).
  // At 0.99 the high critic chased the fixed point of a policy that stands 11 m from the goal
  // (20 steps of -11 m a subtask / (1 - 0.99) = -22,000; loss 1e4 -> 1e6, mean Q -2,100 ->
  // -6,500 over 100k-1.2M) and could not tell one subgoal from another there: seed 1 pushed the
  // block into the chasm and crossed from 150k, then stood in the far corner, success_final 0
  // at all 25 evaluations to 1.25M (bench/results/trials/antfall-olddefaults-s1). At 0.96 the
  // same seed turned to the goal from 450k: 0.6 at 450k, 1.0 at 500k, 0.5-1.0 at most
  // evaluations after (agent/brhpo/README.md, "AntFall").
  if (name == "AntFall") c.high_gamma = 0.96f;
  // HumanoidMaze: paid for staying up, and reset when down, as gym's humanoid. On the distance
  // rewards alone the humanoid fell within 10 steps of every reset and lay there: upright 0.00
  // to 900k (bench/results/learning: the run now in trials/humanoid-distance-only-s1); with a
  // bonus of 5 and no reset the same (0.01 to 175k, trials/humanoid-upright5-s1: 99 % of its
  // data was of a humanoid lying down). With a bonus of 30, above the low level's most negative
  // reward (about -27), and a reset on a fall, its evaluation episodes stood 82 % of their steps
  // at 800k (bench/README.md, "HumanoidMaze").
  if (name == "HumanoidMaze") {
    c.upright_bonus = 30.0f;
    c.fall_terminal = true;
  }
  // Reacher3D observes q, the target and qd, not the tip psi(s) (Pusher observes it).
  if (name == "Reacher3D") c.observe_achieved = true;
  if (name == "Pusher") c.high_relabel = 0;  // psi(s) is the tip, the task judges the puck
  if (name == "Reacher3D" || name == "Pusher") {
    // Subgoals the low level can reach and learns to reach. With the world's +-1 m box 57-96 %
    // of the subgoals lay beyond the arm's 0.989 m reach and the low level barely followed
    // them; hindsight subgoals (low_relabel), the reach ball (clip_reach), a wider high-level
    // exploration (target entropy 0 per dimension) and a +-0.4 m box (the tip covers 0.35-0.5 m
    // in 10 steps) together took seed 1, which never passed 0.1 with the old defaults, to
    // success_final 0.8-0.9 from 76k (bench/results/trials/r3-lr4-reach-hte0-r04-s1; the
    // +-0.3 m box that failed above had raw observations and no hindsight subgoals).
    c.low_relabel = 4;
    c.clip_reach = true;
    c.subgoal_range = 0.4f;
    // The high level's side of the arm (agent/brhpo/README.md, "Reacher3D", eighth and ninth
    // sittings). reach_floor: near the target the ratio's singularity for a "stay here" subgoal
    // pushed the subgoals outwards and 26 % of the subtasks that started in the goal ball ended
    // outside it; floored, 99 % stayed. A fixed temperature of 1 and a discount of 0.9 per
    // subtask: at gamma 0.99 the high critic bootstrapped towards a fixed point near -400 and
    // diverged late (seed 2: loss 95 -> 6,500, Q -61 -> +316 for rewards <= 0; 0.00 over the
    // last three evaluations); at 0.9 it stayed bounded (loss 90, Q about -10). Seeds 1-3 with
    // these four keys and high_alpha 1: 0.90 / 0.73 / 1.00 (trials/r3-ninth-defaults-s1..3);
    // with 0.3, a fixed temperature that lets the high level place its "stay" subgoals closer
    // to the target, 1.00 / 0.83 / 0.97 (bench/results/learning/Reacher3D-brhpo-s1..3).
    // Pusher, whose tip is the same kind of arm's: with the generic defaults (the +-1 m box,
    // no hindsight subgoals, the automatic temperature) its tip was asked to go 0.9-1.0 m a
    // subtask, covered 0.2 m, and never moved the puck (seeds 1-2 at 500k: 0.20 and 0.00
    // success_final, R 0.92-0.99; bench/results/trials/pusher-generic-s1, -s2); with these
    // seven keys (given by --set, the same config) seed 1 reached 0.6-1.0 at 75-200k, then
    // 0-0.5; 0.40 over all 20 evaluations against 0.08 and 0.01, 0.37 over the last three, R
    // 0.60 (bench/results/learning/Pusher-brhpo-s1).
    c.reach_floor = 0.1f;
    c.high_auto_entropy = false;
    c.high_alpha = 0.3f;
    c.high_gamma = 0.9f;
  }
  // The measured target, should high_auto_entropy be set again (Reacher3D's trial above).
  if (name == "Reacher3D") c.high_target_entropy = 0.0f;
  return c;
}

std::vector<std::string> PresetNames() { return {"default", "paper"}; }

void ApplyPreset(BrhpoConfig* c, const std::string& preset) {
  if (preset == "default") return;
  if (preset != "paper") {
    throw Error(Location{"", 0, 0, "preset"}, "unknown preset '" + preset +
                                                  "' (expected default or paper)" +
                                                  DidYouMean(preset, PresetNames()));
  }
  const std::string name = WorldName(c->world);
  c->high_auto_entropy = name == "AntPush" || name == "AntFall";  // the paper's table
  c->subgoal_range = 0.0f;                                        // the world's own box
  if (name == "PointMaze") c->k = 20;  // the paper's maze table (PointMaze is not a paper task)
  c->high_normalized = false;
  c->clip_subgoals = false;
  c->clip_reach = false;
  c->high_target_entropy = -1.0f;
  c->bonus_r_max = 0.0f;
  c->reach_floor = 0.0f;
  c->observe_achieved = false;
  c->normalize_obs = false;
  c->failure_terminal = true;
  c->high_relabel = 0;
  c->low_relabel = 0;
  c->low_goal_relative = false;
  c->low_egocentric = false;
  c->low_alpha = 0.2f;
  c->high_gamma = 0.0f;
  c->high_alpha = 0.2f;
  c->upright_bonus = 0.0f;
  c->fall_terminal = false;
  c->value_cap = false;
}

void SetConfigValue(BrhpoConfig* config, const std::string& key, const std::string& value,
                    const Location& where) {
  const Key& k = FindKey(key, where);
  Location at = where;
  at.field = key;
  k.set(config, value, at);
}

std::string GetConfigValue(const BrhpoConfig& config, const std::string& key) {
  return FindKey(key, {}).get(config);
}

std::vector<std::string> ConfigKeys() {
  std::vector<std::string> names;
  for (const Key& k : Keys()) names.push_back(k.name);
  return names;
}

std::vector<std::pair<std::string, std::string>> ConfigValues(const BrhpoConfig& config) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const std::string& k : ConfigKeys()) values.emplace_back(k, GetConfigValue(config, k));
  return values;
}

std::vector<std::string> KeysIgnoredBy(Algo algo) {
  switch (algo) {
    case Algo::kSac:
      return {"k",
              "lambda1",
              "lambda2",
              "distance",
              "reachability_eps",
              "subgoal_range",
              "high_update_every",
              "high_reward_scale",
              "high_normalized",
              "clip_subgoals",
              "clip_reach",
              "bonus_r_max",
              "reach_floor",
              "high_relabel",
              "low_relabel",
              "low_goal_relative",
              "low_egocentric",
              "high_replay",
              "high_gamma",
              "high_alpha",
              "high_auto_entropy",
              "high_target_entropy"};
    case Algo::kNoReg:
      return {"lambda1"};
    case Algo::kNoBonus:
      return {"lambda2", "bonus_r_max"};
    case Algo::kVanilla:
      return {"lambda1", "lambda2", "bonus_r_max", "reach_floor"};
    case Algo::kReleased:
      return {"lambda1", "bonus_r_max", "reach_floor"};
    case Algo::kBrhpo:
      break;
  }
  return {};
}

std::vector<std::pair<std::string, std::string>> ConfigValuesRead(const BrhpoConfig& config) {
  const std::vector<std::string> ignored = KeysIgnoredBy(config.algo);
  std::vector<std::pair<std::string, std::string>> values;
  for (auto& kv : ConfigValues(config)) {
    if (std::find(ignored.begin(), ignored.end(), kv.first) == ignored.end()) {
      values.push_back(std::move(kv));
    }
  }
  return values;
}

void ApplyConfigAssignment(BrhpoConfig* config, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw Error("--set '" + assignment + "': expected key=value");
  }
  SetConfigValue(config, Trim(assignment.substr(0, eq)), Trim(assignment.substr(eq + 1)));
}

std::string ConfigToText(const BrhpoConfig& config) {
  std::string out =
      "# brhpo resolved configuration (key = value; `brhpo train --config` reads it back)\n";
  for (const Key& k : Keys()) out += k.name + " = " + k.get(config) + "\n";
  return out;
}

void ApplyConfigText(BrhpoConfig* config, const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    const std::string body = Trim(hash == std::string::npos ? line : line.substr(0, hash));
    if (body.empty()) continue;
    const size_t eq = body.find('=');
    if (eq == std::string::npos) {
      throw Error(Location{file, number, 0, ""}, "expected 'key = value', got '" + body + "'");
    }
    SetConfigValue(config, Trim(body.substr(0, eq)), Trim(body.substr(eq + 1)),
                   Location{file, number, 0, ""});
  }
}

void ApplyConfigFile(BrhpoConfig* config, const std::string& path) {
  ApplyConfigText(config, ReadWholeFile(path), path);
}

namespace {

// ResolveConfig with value_cap's default replaced by cap_default before any source is applied.
BrhpoConfig ResolveWithCapDefault(const ConfigSources& a, const WorldAgentBlock& world_block,
                                  const std::string& world, bool cap_default) {
  BrhpoConfig c = DefaultConfigFor(world);
  c.value_cap = cap_default;
  if (world_block) {
    for (const auto& [key, value] : world_block(world)) {
      SetConfigValue(&c, key, value, Location{world + " (its agent: block)", 0, 0, key});
    }
  }
  ApplyPreset(&c, a.preset);
  if (!a.config_file.empty()) ApplyConfigFile(&c, a.config_file);
  c.world = world;
  if (!a.algo.empty()) SetConfigValue(&c, "algo", a.algo, Location{"--algo", 0, 0, ""});
  if (a.steps > 0) c.steps = a.steps;
  if (a.seed >= 0) c.seed = static_cast<uint64_t>(a.seed);
  for (const std::string& s : a.sets) ApplyConfigAssignment(&c, s);
  return c;
}

}  // namespace

BrhpoConfig ResolveConfig(const ConfigSources& a, const WorldAgentBlock& world_block) {
  std::string world = a.world;
  if (world.empty() && !a.config_file.empty()) {
    BrhpoConfig probe;
    ApplyConfigFile(&probe, a.config_file);
    world = probe.world;
  }
  if (world.empty()) world = "AntMaze";
  BrhpoConfig c = ResolveWithCapDefault(a, world_block, world, true);
  // The released formulas' coded bonus is positive and unbounded (R' = r_l(last) / r_l(first)),
  // so no value bound exists to cap at: for algo=released value_cap defaults to off. Resolved
  // again with the other default, a value_cap that no source set follows it; one that a source
  // set to true stays, and Validate refuses it.
  if (c.algo == Algo::kReleased && c.value_cap) {
    BrhpoConfig off = ResolveWithCapDefault(a, world_block, world, false);
    if (!off.value_cap) c = off;
  }
  c.Validate();
  return c;
}

}  // namespace brhpo
