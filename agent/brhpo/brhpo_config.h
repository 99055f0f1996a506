// BrhpoConfig: every setting of a BrHPO (or baseline) training run, as a plain struct with the
// paper's defaults (docs/algorithm.md), plus the key=value table that the CLI, config files
// and the resolved-config file of a run directory all go through.
//
// Precedence when a run is set up (ResolveConfig): DefaultConfigFor(world) < the world file's
// `agent:` block < --preset < --config FILE < --algo, --steps, --seed < --set key=value. The
// resolved struct is written to <run>/config.txt in the same `key = value` format that --config
// reads back.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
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
  // Gaussian noise (m) on the robot's (x, y) after every step, in training and evaluation (the
  // paper's stochastic variants: 0.01, 0.05, 0.1); negative = the world file's own
  // `noise_sigma` (0 in every shipped world). Written and read as "world" or a number >= 0.
  float noise_sigma = -1.0f;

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

  // ---- Scales the paper leaves open (brhpo.md, "Scales the paper leaves open") ----
  // Defaults chosen by measured runs (agent/brhpo/README.md lists each with its run);
  // ApplyPreset(config, "paper") sets the paper's literal values (the first column).
  //   key                 paper   default
  // High-level SAC in normalized units: its policy, critics, entropy and target entropy see
  // u in [-1, 1]^d, and the agent maps g_rel = center + half_range * u. Off: the SAC acts in
  // the subgoal box itself (log pi then carries -sum log half_range).
  bool high_normalized = true;  //  false   true
  // Absolute subgoals psi(s) + g_rel clipped to the world's extent (GoalEnv::goal_bounds).
  bool clip_subgoals = true;  //  false   true
  // Absolute subgoals projected onto the ball psi(s) cannot leave (GoalEnv::goal_reach: the
  // arms' reach around the first moving joint; no effect where a task declares none).
  bool clip_reach = false;  //  false   false
  // R_i in the low-level bonus clipped to [0, bonus_r_max]; 0 = unclipped.
  float bonus_r_max = 2.0f;  //  0       2
  // The denominator of R_i (Eq. 4) and of the high level's R~ (Eq. 7) floored at this many
  // goal-space units wherever they are learnt from (the low bonus, its hindsight copies, the
  // lambda1 term); the reported R (train.csv, eval.csv) stays the paper's. Without it a
  // "stay here" subgoal scores drift / ~0: the bonus saturates whatever the low level does and
  // the lambda1 term pushes the high level's subgoals away from psi(s). 0 = off.
  float reach_floor = 0.0f;  //  0       Reacher3D: 0.1
  // Both levels observe [obs; psi(s)] (the arm's tip is not in its observation).
  bool observe_achieved = false;  //  false   arms: true
  // Both levels' networks see the observation normalized by the running statistics of every
  // training observation, clip((x - mean) / std, -5, 5) (HER's normalizer; goals and subgoals
  // stay in task units). The arms observe joint velocities of 10-70 rad/s and roll angles
  // that wind up to +-50 rad; raw, their critics diverged (agent/brhpo/README.md).
  bool normalize_obs = false;  //  false   arms and ant worlds: true
  // A physics failure stops the bootstrap like a real termination (true: the failure is worth
  // 0, more than any negative return; false: it bootstraps like a time limit).
  bool failure_terminal = false;  //  true    false
  // Hindsight relabelling of the high level: at each episode end, every subtask of the episode
  // is stored this many extra times in D_h with the task goal replaced by a psi(s) the episode
  // reached at or after the subtask's end, and r_h recomputed with the task's reward for that
  // goal (GoalEnv::TaskReward). 0 = off.
  int high_relabel = 4;  //  0       4
  // Hindsight relabelling of the low level: every transition of a subtask is stored this many
  // extra times in D_l with the subgoal replaced by a psi(s) reached later in the same subtask,
  // and Eq. 8's r_l - lambda2 R recomputed for that subgoal (R from the subtask's own start and
  // end). 0 = off.
  int low_relabel = 0;  //  0       0
  // The low level's goal input: the subgoal relative to where the agent is, g - psi(s_t),
  // recomputed at every step (HIRO's, HRAC's and HIGL's low levels; the subgoal g itself stays
  // fixed for the subtask, and so do the rewards). false: the absolute g, the paper's and the
  // released code's. With absolute subgoals and an observation that holds the position, the
  // low level can learn to act on where it is rather than on where it is sent.
  bool low_goal_relative = false;  //  false   false
  // An egocentric low level: its observation inputs hold zeros where the observation holds
  // psi(s) (the mazes' x and y, GoalEnv::achieved_in_observation) and, with observe_achieved,
  // in the appended psi(s); its goal input is g - psi(s_t) (needs low_goal_relative). It cannot
  // then act on where in the maze it is, only on where it is sent: a low level that sees its
  // position learns to hold still at the task's goal whatever its subgoal says (`brhpo probe`,
  // agent/brhpo/README.md). The high level sees everything. Not for the arms (their psi(s) is
  // not an observation entry).
  bool low_egocentric = false;  //  false   false
  // Both levels' critic targets bootstrap from min(min_j Q'_j, Q_max), the most a policy could
  // earn when no reward is above LowRewardMax (every reward of this project's tasks and of Eq.
  // 8's shaped low reward is <= 0, plus upright_bonus; SacConfig::reward_max). A target above
  // Q_max is an overestimate no policy can realize; capped, the critic cannot feed on its own
  // overestimates. It acts only then: a run whose targets stay below the bound is bit for bit
  // the uncapped one (AntMazeSmall seed 1 to 1M; AntFall seed 2 until 697,500), and where a low
  // critic diverged it held it (AntFall seed 2 from 744k, AntBigMaze at 2.95M, AntMazeSmall at
  // sigma 0.01; agent/brhpo/README.md, "value_cap is on by default"). Not with algo=released,
  // whose coded bonus is positive and unbounded: ResolveConfig turns it off there.
  bool value_cap = true;  //  false   true
  // Added to the reward of the policy that moves the joints (the low level; the flat `sac`
  // agent) at every step the robot is up, in a world that counts falls (its `fall_height`:
  // HumanoidMaze). The distance rewards alone pay a humanoid as much for crawling as for
  // walking, and it falls at once and lies (agent/brhpo/README.md, "HumanoidMaze"); gym's
  // humanoid pays 5 a step for staying up. The high level's reward and every reported return
  // stay the task's. 0 = off.
  float upright_bonus = 0.0f;  //  0       0
  // A fall ends the training episode (gym's humanoid resets when it is down): a real
  // termination for the joint-moving policy, which so loses the upright bonuses it would have
  // earned, and a time limit for the high level, which bootstraps (its task rewards are all
  // negative, so a termination would make an early end worth more than going on). Evaluation
  // episodes go on after a fall, as the task does. Needs upright_bonus > 0, and is exploit-free
  // only where the bonus outweighs the low level's most negative reward (-D - lambda2 R, about
  // -27 on HumanoidMaze: D up to 7 m in its +-5 m box, lambda2 R up to 20 with bonus_r_max 2).
  bool fall_terminal = false;  //  false   false

  // ---- SAC, both levels (paper appendix) ----
  int batch_size = 128;          // samples per update (paper)
  int64_t high_replay = 100000;  // capacity of D_h (paper 1e5)
  int64_t low_replay = 1000000;  // capacity of D_l (paper 1e6); also the flat SAC's buffer
  int hidden_width = 256;        // units per hidden layer (paper)
  int hidden_layers = 2;         // hidden layers (paper)
  float gamma = 0.99f;           // discount per transition at each level (paper)
  // The high level's discount per subtask, when > 0 (0: gamma, the paper's). Both levels
  // bootstrap through the time limit, so with gamma 0.99 per subtask the high level's horizon
  // is about 100 subtasks, many episodes (agent/brhpo/README.md, "Reacher3D", eighth sitting).
  float high_gamma = 0.0f;         // paper 0; Reacher3D, Pusher 0.9; AntFall 0.96
  float tau = 0.005f;              // Polyak factor (paper)
  int target_update_interval = 2;  // updates between target updates (paper)
  float critic_lr = 1e-3f;         // Q learning rate (paper)
  float policy_lr = 1e-4f;         // policy learning rate (paper)
  float alpha_lr = 3e-4f;          // log-alpha learning rate when auto-tuning (paper)
  float high_alpha = 0.2f;         // high-level temperature (initial when auto); Reacher3D: 0.3
  float low_alpha = 0.2f;          // low-level entropy temperature (initial when auto)
  bool high_auto_entropy = false;  // paper: AntPush, AntFall only; default: all but Reacher3D
  // The high level's automatic-entropy target per subgoal dimension (SAC's -dim: -1; in the
  // normalized units of high_normalized the uniform policy has log 2 = 0.69 per dimension).
  float high_target_entropy = -1.0f;
  bool low_auto_entropy = false;  // paper table: off everywhere
  // The low level's automatic-entropy target per action dimension (low_auto_entropy only), in
  // the units of its action box scaled to [-1, 1], as high_target_entropy: -1 is SAC's -dim
  // there, -dim + sum_i log h_i nats of the env's actions (h_i the box's half-widths). SAC's -dim
  // in the env's own units would, for the ant's +-30 N m, aim 8 nats below 0 against the uniform
  // policy's 32.8: it would lower alpha until the policy is nearly deterministic.
  float low_target_entropy = -1.0f;
  int threads = 2;  // SAC update threads (1 or 2; results are identical)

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
  // The most one stored low-level reward can be: the task reward and r_l - lambda2 R are <= 0,
  // plus upright_bonus, times low_reward_scale (the high level's is 0). value_cap's and the
  // divergence warning's bound.
  float LowRewardMax() const { return low_reward_scale * upright_bonus; }
};

// Named bundles of settings applied on top of a world's defaults: "paper" (the paper's literal
// constants: the world's own subgoal box, env-unit high-level SAC, no clipping, the paper's
// auto-entropy column, physics failures terminal) and "default" (no change). Throws
// brhpo::Error naming the presets for an unknown name.
void ApplyPreset(BrhpoConfig* config, const std::string& preset);
std::vector<std::string> PresetNames();

// A world's name: a world file's path reduced to its stem ("worlds/AntMaze.yaml" -> "AntMaze"),
// a name as it is. Used for the per-world defaults, run directory names and checkpoint checks.
std::string WorldName(const std::string& world);

// The shipped worlds' names (worlds/*.yaml), the ones DefaultConfigFor knows; config_test
// checks that the list and the files agree.
std::vector<std::string> ShippedWorldNames();
// Whether DefaultConfigFor has defaults of its own for this world (its name, or a path's stem,
// is a shipped world's).
bool HasOwnDefaults(const std::string& world);

// Defaults for a world by name (the paper's table of brhpo.md, plus the project's own tasks).
// A path is reduced to its file stem; any other name (a world file of one's own) gets the
// AntMaze defaults, the ant worlds' normalized observations included, with c.world as given.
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
// Every key with its value as text (GetConfigValue), in file order: the config as plain data
// for code that must not see BrhpoConfig.
std::vector<std::pair<std::string, std::string>> ConfigValues(const BrhpoConfig& config);
// The keys an algorithm never reads: for flat SAC every high-level, subgoal and reachability
// key; for the ablations the weight they switch off and what only that weight uses (nobonus,
// vanilla: bonus_r_max; vanilla, released: reach_floor). trainer_test checks that changing any
// of them changes nothing a run does.
std::vector<std::string> KeysIgnoredBy(Algo algo);
// ConfigValues less KeysIgnoredBy(config.algo): what tells one run's configuration from
// another's. `brhpo report` and `plot` group runs by it (experiments/ sees only this plain
// data), so that flat SAC runs made before and after a world's high-level defaults changed
// form one group.
std::vector<std::pair<std::string, std::string>> ConfigValuesRead(const BrhpoConfig& config);

// "key=value" (as given to --set). Throws brhpo::Error naming the text if there is no '='.
void ApplyConfigAssignment(BrhpoConfig* config, const std::string& assignment);

// The whole config as `key = value` lines with a comment header (what config.txt holds).
std::string ConfigToText(const BrhpoConfig& config);
// Applies a `key = value` file (blank lines and # comments allowed) on top of *config.
// Errors name the file, the line and the key. `text` is the file's contents.
void ApplyConfigText(BrhpoConfig* config, const std::string& text, const std::string& file);
// Reads and applies a config file.
void ApplyConfigFile(BrhpoConfig* config, const std::string& path);

// What a new run's configuration is made of (`brhpo train`'s flags), in increasing precedence
// after the world's defaults.
struct ConfigSources {
  std::string world;  // a shipped world's name or a world file; "": config_file's, else AntMaze
  std::string preset = "default";
  std::string config_file;        // --config ("" = none)
  std::string algo;               // --algo ("" = unchanged)
  int64_t steps = 0;              // --steps (0 = unchanged)
  int64_t seed = -1;              // --seed (< 0 = unchanged)
  std::vector<std::string> sets;  // --set key=value, in order
};
// The world file's `agent:` block as config assignments (worlds' AgentDefaults::Assignments),
// for the world as named; the caller loads the file, so that this module needs no world loader.
using WorldAgentBlock =
    std::function<std::vector<std::pair<std::string, std::string>>(const std::string& world)>;
// DefaultConfigFor(world) < world_block(world) < preset < config_file < algo, steps, seed <
// sets, validated. Errors name the source (the world file's agent block, the config file and
// line, --algo, the --set text).
BrhpoConfig ResolveConfig(const ConfigSources& sources, const WorldAgentBlock& world_block);

}  // namespace brhpo
