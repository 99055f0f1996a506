// RunDirectory: the files of one training run (design.md, "A run directory").
//
//   <run>/config.txt            the resolved BrhpoConfig (`key = value`; --config reads it back)
//   <run>/train.csv             one row per training episode (columns: kTrainColumns)
//   <run>/eval.csv              one row per evaluation (columns: kEvalColumns)
//   <run>/checkpoints/latest.ckpt            the newest full state (what --resume loads)
//   <run>/checkpoints/previous.ckpt          the full state before it (--resume's fallback)
//   <run>/checkpoints/step_<NNNNNNNNN>.ckpt  a snapshot of the policy (no replays) every
//                                            checkpoint_every steps, for eval, render, best
//   <run>/trajectories/step_<NNNNNNNNN>_ep<E>.json  recorded evaluation episodes
//                                               (common/TRAJECTORY.md)
//
// Checkpoints are agent/sac/checkpoint.h files (atomic, checksummed) with the trainer's
// sections plus "run" (wall-clock seconds so far). CSV rows are flushed as they are written;
// on resume the rows after the checkpoint's step are dropped, so a resumed run's files equal
// the uninterrupted run's (apart from the wall-clock columns wall_s and steps_per_s).
// Every failure throws brhpo::Error naming the file.
#pragma once

#include <atomic>
#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/evaluate.h"
#include "agent/brhpo/trainer.h"
#include "agent/sac/checkpoint.h"
#include "common/trajectory.h"

namespace brhpo {

// One writer per run: an exclusive flock(2) on <run>/.lock, held for the lifetime of the
// object. The kernel releases it when the process ends, however it ends (a crash or kill -9
// leaves no stale lock). Acquire throws brhpo::Error naming the run, with the holder's pid,
// when another process holds it.
class RunLock {
 public:
  static RunLock Acquire(const std::string& run_path);
  RunLock(RunLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  RunLock& operator=(RunLock&&) = delete;
  RunLock(const RunLock&) = delete;
  ~RunLock();

 private:
  explicit RunLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

inline constexpr const char* kTrainColumns =
    "step,episode,length,return,success,final_distance,reachability,subtasks,random_phase,"
    "low_updates,high_updates,low_critic_loss,low_actor_loss,low_alpha,high_critic_loss,"
    "high_actor_loss,high_alpha,high_reg_term,low_entropy,high_entropy,low_mean_q,high_mean_q,"
    "physics_failed,r_p50,r_p90,r_max,high_saturation,subgoal_norm,reach,subgoal_free,"
    "subgoal_clipped,high_q_grad,high_reg_grad,low_value_capped,high_value_capped,fell,upright,"
    "wall_s,steps_per_s";
inline constexpr const char* kEvalColumns =
    "step,episodes,success_final,success,final_distance,return,reachability,r_p50,r_p90,r_max,"
    "high_saturation,subgoal_free,fell,r_to_success,physics_failed,upright,wall_s";

// runs/<world stem>/<UTC time YYYYmmdd-HHMMSS>-s<seed>
std::string DefaultRunDirectory(const BrhpoConfig& config);

// The numbered checkpoint (checkpoints/step_N.ckpt) whose evaluation in eval.csv scored best:
// the highest success_final (the paper's measure), then success at any step, then the lowest
// final distance, the later step on a tie. Throws a
// brhpo::Error naming eval.csv (and the line) when it is unreadable or no numbered checkpoint
// has an evaluation at its step.
std::string BestCheckpoint(const std::string& run_path);

// The checkpoint a command option names: "" is the run's latest.ckpt, "best" is
// BestCheckpoint(run_path), anything else is a file path, as given.
std::string ResolveCheckpoint(const std::string& run_path, const std::string& option);

// The resolved config of a run directory, read from its config.txt alone (no log is opened),
// onto the paper preset (a key an older config.txt lacks takes the value it had before the key
// existed): what resume, `brhpo eval`, `brhpo render` and `brhpo plot` read of a run. Throws
// brhpo::Error naming the run: "no such run directory", "not a run directory (no
// config.txt)", or the file's own errors.
BrhpoConfig ReadRunConfig(const std::string& run_path);

// The trajectories recorded in <run>/trajectories/ (WriteTrajectories) at one training step,
// `step` or, when step < 0, the newest recorded; ordered by episode, at most `episodes` of
// them (0 = all). Throws brhpo::Error naming the folder when it is missing, holds no *.json
// trajectory, or holds none at `step` (field --step); and ReadTrajectory's errors.
std::vector<Trajectory> ReadRecordedTrajectories(const std::string& run_path, int64_t step,
                                                 int episodes = 0);
// Every trajectory recorded at a training step in [from, to] (to < 0: no upper end), ordered by
// step, then episode. Throws like ReadRecordedTrajectories, and (field --from) when none lies
// in the window.
std::vector<Trajectory> ReadRecordedTrajectoriesBetween(const std::string& run_path, int64_t from,
                                                        int64_t to);

// What `brhpo plot` reads of a path it is given: a run directory's eval.csv with the run's
// world, algorithm and config (ConfigValuesRead: the keys its algorithm reads) when it holds a
// config.txt, or an eval.csv file (or a folder without config.txt) known only by its path.
struct EvalLog {
  std::string eval_csv;  // the file to read
  // With a config: the world's file stem and AlgoName; without: the path, lexically normal,
  // and "".
  std::string world, algo;
  std::vector<std::pair<std::string, std::string>> config;  // empty without a config.txt
};
// Throws brhpo::Error naming the path: "no eval.csv (is this a run directory?)" for a folder
// without one, "no such run directory or eval.csv file", or ReadRunConfig's errors.
EvalLog FindEvalLog(const std::string& path);

// The checkpoint `--resume` continues from: latest.ckpt when it is intact, otherwise
// previous.ckpt, otherwise the newest intact numbered checkpoint that holds the replays (an
// older run's; a file that Checkpoint::Load reads without error: magic, version, sizes,
// checksum). Policy snapshots are passed over. `skipped` lists each file passed over with the
// reason ("path: message"). Throws brhpo::Error naming the run when no checkpoint is intact.
struct ResumePoint {
  Checkpoint checkpoint;
  std::string path;
  std::vector<std::string> skipped;
};
ResumePoint FindResumePoint(const std::string& run_path);

class RunDirectory {
 public:
  // Creates the folder (and parents) and writes config.txt and the CSV headers. Throws if the
  // folder already holds a run (a config.txt).
  static RunDirectory Create(const std::string& path, const BrhpoConfig& config);
  // Opens an existing run; config() is read from its config.txt.
  static RunDirectory Open(const std::string& path);

  const std::string& path() const { return path_; }
  const BrhpoConfig& config() const { return config_; }
  // Rewrites config.txt (e.g. after a resume changed the budget).
  void WriteConfig(const BrhpoConfig& config);

  void AppendTrain(const EpisodeMetrics& m, double wall_s, double steps_per_s);
  void AppendEval(const EvalResult& eval, double wall_s);
  void WriteTrajectories(const EvalResult& eval) const;

  // Saves trainer's full state to latest.ckpt (the file it replaces becomes previous.ckpt), and
  // when numbered a policy snapshot to the numbered file; returns the path written last.
  std::string SaveCheckpoint(const Trainer& trainer, double wall_s, bool numbered) const;
  std::string LatestCheckpoint() const;    // path of latest.ckpt (may not exist)
  std::string PreviousCheckpoint() const;  // path of previous.ckpt (may not exist)
  // After a resume from another file than latest.ckpt (FindResumePoint's fallback): that file
  // becomes latest.ckpt (a hard link, or a copy), so the damaged one it replaces never becomes
  // previous.ckpt at the next checkpoint.
  void AdoptAsLatest(const std::string& checkpoint_path) const;
  // Loads a checkpoint into trainer, drops CSV rows after its step (and a last row that a kill or
  // a full disk left unfinished), removes the temporary files an interrupted atomic write left
  // behind, and returns the checkpoint's wall_s. The caller holds the run's RunLock.
  double Resume(Trainer* trainer, const Checkpoint& checkpoint);
  double Resume(Trainer* trainer, const std::string& checkpoint_path);

 private:
  explicit RunDirectory(std::string path) : path_(std::move(path)) {}
  void OpenCsvs();

  std::string path_;
  BrhpoConfig config_;
  std::ofstream train_csv_, eval_csv_;
};

// How TrainInRunDirectory reports and stops.
struct TrainLoopOptions {
  // Called about every progress_seconds of wall time (and at the end) with the trainer.
  std::function<void(const Trainer& trainer, double wall_s)> progress;
  double progress_seconds = 1.0;
  // Called after every training episode, once its rows are written (before a checkpoint).
  std::function<void(const Trainer& trainer)> on_episode;
  // When it becomes true, training stops at the next episode end with a checkpoint.
  const std::atomic<bool>* stop = nullptr;
};

// What TrainInRunDirectory did.
struct TrainLoopResult {
  bool interrupted = false;     // stopped by options.stop before the budget was spent
  std::string last_checkpoint;  // path of the last checkpoint written
  double wall_s = 0;            // wall-clock seconds of the run so far (resumes included)
};

// Runs trainer until it is done (or stopped), appending each episode to train.csv, each
// evaluation to eval.csv (and its trajectories), writing numbered checkpoints when due and a
// final one (latest.ckpt) at the end. wall_s_before: seconds already spent (resumed runs).
TrainLoopResult TrainInRunDirectory(Trainer* trainer, RunDirectory* dir,
                                    const TrainLoopOptions& options, double wall_s_before = 0);

}  // namespace brhpo
