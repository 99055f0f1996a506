// BrhpoConfig: every setting of a BrHPO (or baseline) training run, as a plain struct with the
// paper's defaults (shared/spec/brhpo.md), plus the key=value table that the CLI, config files
// and the resolved-config file of a run directory all go through.
//
// Precedence when a run is set up (app/cmd_train.cc): DefaultConfigFor(world) < the world
// file's `agent:` block < --config FILE < --set key=value. The resolved struct is written
// to <run>/config.txt in the same `key = value` format that --config reads back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "agent/brhpo/reachability.h"

namespace brhpo {

// Which algorithm a run trains (brhpo.md, "Variants and baselines").
enum class Algo {
  kBrhpo,     // both mechanisms: high-level regularization (lambda1) and low-level bonus (lambda2)
  kVanilla,   // two plain SAC levels: lambda1 = lambda2 = 0
  kNoReg,     // lambda1 = 0
  kNoBonus,   // lambda2 = 0
  kSac,       // flat goal-conditioned SAC on the task reward, no hierarchy
  kReleased,  // the released code's formulas: low reward 2 r_l + lambda2 R', no reg gradient
};

// "brhpo", "vanilla", ... (the names the CLI takes).
std::string AlgoName(Algo algo);
// Throws brhpo::Error listing the names (with a did-you-mean) for an unknown name.
Algo ParseAlgo(const std::string& name);

struct BrhpoConfig {
  // ---- The run ----
  std::string world = "AntMaze";  // world name or file; the paper's headline task by default
  Algo algo = Algo::kBrhpo;       // variant or baseline to train
  uint64_t seed = 1;              // one seed drives every random draw of the run
  int64_t steps = 3000000;        // env steps of training (paper: 3e6 mazes, 5e5 arm tasks)

  // ---- BrHPO (paper sections 2-3) ----
  int k = 20;             // subtask horizon, env steps (paper table: 20 mazes, 10 arms)
  float lambda1 = 2.0f;   // weight of the high-level reachability term (Eq. 7)
  float lambda2 = 10.0f;  // weight of the low-level reachability bonus (Eq. 8)
  DistanceKind distance = DistanceKind::kL2;  // D of Eqs. 3-4 (paper ablates L1, L2, Linf)
  float reachability_eps = 1e-6f;             // a denominator below this counts as 0 (R = 0)
  int64_t start_steps = 5000;  // uniform random subgoals and actions first (paper: 5e3)
  // Relative subgoal box: 0 = the world's (mazes [-10, 10]^d, sized for S = 8 ant mazes);
  // r > 0 = [-r, r]^d.
  float subgoal_range = 0.0f;
  int high_update_every = 0;  // env steps per high-level update; 0 = k (one per subtask)
  int low_update_every = 1;   // env steps per low-level update (paper: 1)
  // Multipliers of the reward each level learns from (the released code's high_reward_scale
  // and low_reward_scale, 1 in the paper and in every released config). Low: the stored
  // s_l * (r_l - lambda2 R_i); high: s_h * r_h and the actor's term s_h * lambda1 * R~, so that
  // a scale keeps the paper's lambda ratios and changes only the weight of the entropy terms
  // (and the critics' magnitude). The flat `sac` agent uses low_reward_scale. No metric
  // changes (returns are always the task's own rewards).
  float high_reward_scale = 1.0f;
  float low_reward_scale = 1.0f;

  // ---- SAC, both levels (paper appendix) ----
  int batch_size = 128;            // samples per update (paper)
  int64_t high_replay = 100000;    // capacity of D_h (paper 1e5)
  int64_t low_replay = 1000000;    // capacity of D_l (paper 1e6); also the flat SAC's buffer
  int hidden_width = 256;          // units per hidden layer (paper)
  int hidden_layers = 2;           // hidden layers (paper)
  float gamma = 0.99f;             // discount per transition at each level (paper)
  float tau = 0.005f;              // Polyak factor (paper)
  int target_update_interval = 2;  // updates between target updates (paper)
  float critic_lr = 1e-3f;         // Q learning rate (paper)
  float policy_lr = 1e-4f;         // policy learning rate (paper)
  float alpha_lr = 3e-4f;          // log-alpha learning rate when auto-tuning (paper)
  float high_alpha = 0.2f;         // high-level entropy temperature (initial when auto)
  float low_alpha = 0.2f;          // low-level entropy temperature (initial when auto)
  bool high_auto_entropy = false;  // paper table: on for AntPush and AntFall only
  bool low_auto_entropy = false;   // paper table: off everywhere
  int threads = 2;                 // SAC update threads (1 or 2; results are identical)

  // ---- Evaluation and the run directory ----
  int64_t eval_every = 25000;  // env steps between evaluations (mazes 25k, arms 4k)
  int eval_episodes = 10;      // deterministic episodes per evaluation (paper: 10)
  int record_episodes = 3;     // evaluation episodes saved as trajectories (<= eval_episodes)
  int64_t checkpoint_every = 100000;  // env steps between numbered checkpoints (0 = only last)

  // Throws brhpo::Error naming the first field that is out of range.
  void Validate() const;

  // The weights the variant actually uses (0 where the variant switches a term off).
  float EffectiveLambda1() const;
  float EffectiveLambda2() const;
  bool hierarchical() const { return algo != Algo::kSac; }
  int HighUpdateEvery() const { return high_update_every > 0 ? high_update_every : k; }
};

// Defaults for a world by name (the paper's table of brhpo.md, plus the project's own tasks).
// A path is reduced to its file stem; an unknown name gets the AntMaze defaults.
BrhpoConfig DefaultConfigFor(const std::string& world);

// Sets one key from text. Throws brhpo::Error with the location (file, line) given and the key
// as field: an unknown key (with a did-you-mean), or a value that does not parse or is out of
// range for that key.
void SetConfigValue(BrhpoConfig* config, const std::string& key, const std::string& value,
                    const Location& where = {});
// The value of a key as text (the format SetConfigValue reads). Throws for an unknown key.
std::string GetConfigValue(const BrhpoConfig& config, const std::string& key);
// Every key, in file order.
std::vector<std::string> ConfigKeys();

// "key=value" (as given to --set). Throws brhpo::Error naming the text if there is no '='.
void ApplyConfigAssignment(BrhpoConfig* config, const std::string& assignment);

// The whole config as `key = value` lines with a comment header (what config.txt holds).
std::string ConfigToText(const BrhpoConfig& config);
// Applies a `key = value` file (blank lines and # comments allowed) on top of *config.
// Errors name the file, the line and the key. `text` is the file's contents.
void ApplyConfigText(BrhpoConfig* config, const std::string& text, const std::string& file);
// Reads and applies a config file.
void ApplyConfigFile(BrhpoConfig* config, const std::string& path);

}  // namespace brhpo
