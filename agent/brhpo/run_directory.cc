#include "agent/brhpo/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "agent/brhpo/brhpo.h"
#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/error.h"
#include "common/text.h"
#include "common/trajectory.h"

namespace brhpo {
namespace fs = std::filesystem;
namespace {

// CSV numbers: nine significant digits, so that a float reads back exactly.
std::string Num(double v) { return FormatNumber(v, 9); }

std::string Padded(int64_t step) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%09lld", static_cast<long long>(step));
  return buf;
}

// Keeps the rows whose step column is <= step, under the header `columns` of this
// build: a run started by a build that wrote other columns keeps its rows, each field under
// its own column's name, and columns it did not have left empty.
void TruncateCsv(const std::string& path, int64_t step, const std::string& columns) {
  if (!fs::exists(path)) return;
  std::string text = ReadWholeFile(path);
  // A last line without its newline was cut short (a kill, a full disk): it is not a row.
  const size_t end = text.find_last_of('\n');
  text.resize(end == std::string::npos ? 0 : end + 1);
  std::istringstream in(text);
  size_t fields = 0;  // of the file's header; a row with another count is not a row
  const std::vector<std::string> want = SplitCsvLine(columns);
  std::vector<int> from;  // for each wanted column, its index in the file's rows, or -1
  size_t step_col = 0;
  std::string line, out = columns + "\n";
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (header) {
      const std::vector<std::string> had = SplitCsvLine(line);
      fields = had.size();
      for (const std::string& w : want) {
        const auto it = std::find(had.begin(), had.end(), w);
        from.push_back(it == had.end() ? -1 : static_cast<int>(it - had.begin()));
      }
      const auto step_it = std::find(had.begin(), had.end(), "step");
      if (step_it == had.end()) throw Error(Location{path, 1, 0, "step"}, "no such column");
      step_col = static_cast<size_t>(step_it - had.begin());
      header = false;
      continue;
    }
    const std::vector<std::string> f = SplitCsvLine(line);
    long long row_step = 0;
    if (f.size() != fields || std::sscanf(f[step_col].c_str(), "%lld", &row_step) != 1 ||
        row_step > step) {
      continue;
    }
    for (size_t i = 0; i < from.size(); ++i) {
      if (i > 0) out += ',';
      if (from[i] >= 0 && from[i] < static_cast<int>(f.size()))
        out += f[static_cast<size_t>(from[i])];
    }
    out += '\n';
  }
  WriteFileAtomically(path, out);
}

double Mean(double sum, int64_t n) { return n > 0 ? sum / static_cast<double>(n) : std::nan(""); }

}  // namespace

std::string DefaultRunDirectory(const BrhpoConfig& config) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", &tm);
  return "runs/" + WorldName(config.world) + "/" + stamp + "-s" + std::to_string(config.seed);
}

RunLock RunLock::Acquire(const std::string& run_path) {
  const std::string path = run_path + "/.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error(Location{path, 0, 0, ""},
                std::string("cannot open the lock file: ") + std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {0};
    const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
    ::close(fd);
    std::string holder = n > 0 ? std::string(buf, static_cast<size_t>(n)) : "?";
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw Error(Location{run_path, 0, 0, ""}, "another brhpo train (pid " + holder +
                                                  ") is writing this run; wait for it or stop it");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The pid is only for the message; the lock itself holds.
  }
  return RunLock(fd);
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

RunDirectory RunDirectory::Create(const std::string& path, const BrhpoConfig& config) {
  RunDirectory dir(path);
  if (fs::exists(fs::path(path) / "config.txt")) {
    throw Error(Location{path, 0, 0, ""},
                "already holds a run (config.txt); use --resume or another --out");
  }
  std::error_code ec;
  fs::create_directories(fs::path(path) / "checkpoints", ec);
  if (!ec) fs::create_directories(fs::path(path) / "trajectories", ec);
  if (ec) throw Error(Location{path, 0, 0, ""}, "cannot create run directory: " + ec.message());
  dir.WriteConfig(config);
  WriteFileAtomically(path + "/train.csv", std::string(kTrainColumns) + "\n");
  WriteFileAtomically(path + "/eval.csv", std::string(kEvalColumns) + "\n");
  dir.OpenCsvs();
  return dir;
}

RunDirectory RunDirectory::Open(const std::string& path) {
  RunDirectory dir(path);
  const std::string config_path = path + "/config.txt";
  if (!fs::exists(config_path)) {
    throw Error(Location{path, 0, 0, ""}, "not a run directory (no config.txt)");
  }
  dir.config_ = ReadRunConfig(path);
  dir.config_.Validate();
  dir.OpenCsvs();
  return dir;
}

void RunDirectory::WriteConfig(const BrhpoConfig& config) {
  config_ = config;
  WriteFileAtomically(path_ + "/config.txt", ConfigToText(config));
}

void RunDirectory::OpenCsvs() {
  train_csv_.close();
  eval_csv_.close();
  train_csv_.open(path_ + "/train.csv", std::ios::app);
  eval_csv_.open(path_ + "/eval.csv", std::ios::app);
  if (!train_csv_ || !eval_csv_) {
    throw Error(Location{path_, 0, 0, ""}, "cannot open train.csv / eval.csv for writing");
  }
}

void RunDirectory::AppendTrain(const EpisodeMetrics& m, double wall_s, double steps_per_s) {
  const UpdateTotals& u = m.updates;
  train_csv_ << m.step << ',' << m.episode << ',' << m.length << ',' << Num(m.episode_return) << ','
             << (m.success ? 1 : 0) << ',' << Num(m.final_distance) << ',' << Num(m.reachability)
             << ',' << m.subtasks << ',' << (m.random_phase ? 1 : 0) << ',' << u.low_updates << ','
             << u.high_updates << ',' << Num(Mean(u.low_critic_loss, u.low_updates)) << ','
             << Num(Mean(u.low_actor_loss, u.low_updates)) << ','
             << Num(Mean(u.low_alpha, u.low_updates)) << ','
             << Num(Mean(u.high_critic_loss, u.high_updates)) << ','
             << Num(Mean(u.high_actor_loss, u.high_updates)) << ','
             << Num(Mean(u.high_alpha, u.high_updates)) << ','
             << Num(Mean(u.high_reg_term, u.high_updates)) << ','
             << Num(Mean(u.low_entropy, u.low_updates)) << ','
             << Num(Mean(u.high_entropy, u.high_updates)) << ','
             << Num(Mean(u.low_mean_q, u.low_updates)) << ','
             << Num(Mean(u.high_mean_q, u.high_updates)) << ',' << (m.physics_failed ? 1 : 0) << ','
             << Num(m.r_p50) << ',' << Num(m.r_p90) << ',' << Num(m.r_max) << ','
             << Num(m.saturation) << ',' << Num(m.subgoal_norm) << ',' << Num(m.reach) << ','
             << Num(m.subgoal_free) << ',' << Num(m.subgoal_clipped) << ','
             << Num(Mean(u.high_q_grad, u.high_updates)) << ','
             << Num(Mean(u.high_reg_grad, u.high_updates)) << ','
             << Num(Mean(u.low_value_capped, u.low_updates)) << ','
             << Num(Mean(u.high_value_capped, u.high_updates)) << ',' << Num(m.fell) << ','
             << Num(m.upright) << ',' << Num(wall_s) << ',' << Num(steps_per_s) << '\n';
  train_csv_.flush();
  if (!train_csv_) throw Error(Location{path_ + "/train.csv", 0, 0, ""}, "write failed");
}

void RunDirectory::AppendEval(const EvalResult& eval, double wall_s) {
  const EvalMetrics& m = eval.metrics;
  eval_csv_ << eval.train_step << ',' << m.episodes << ',' << Num(m.success_final) << ','
            << Num(m.success) << ',' << Num(m.final_distance) << ',' << Num(m.episode_return) << ','
            << Num(m.reachability) << ',' << Num(m.r_p50) << ',' << Num(m.r_p90) << ','
            << Num(m.r_max) << ',' << Num(m.saturation) << ',' << Num(m.subgoal_free) << ','
            << Num(m.fell) << ',' << Num(m.r_to_success) << ',' << Num(m.physics_failed) << ','
            << Num(m.upright) << ',' << Num(wall_s) << '\n';
  eval_csv_.flush();
  if (!eval_csv_) throw Error(Location{path_ + "/eval.csv", 0, 0, ""}, "write failed");
}

void RunDirectory::WriteTrajectories(const EvalResult& eval) const {
  // A run copied without its trajectories (config.txt and a checkpoint) gets the folder back.
  std::error_code ec;
  fs::create_directories(fs::path(path_) / "trajectories", ec);
  if (ec) {
    throw Error(Location{path_ + "/trajectories", 0, 0, ""},
                "cannot create the trajectories folder: " + ec.message());
  }
  for (const Trajectory& t : eval.trajectories) {
    WriteTrajectory(t, path_ + "/trajectories/step_" + Padded(eval.train_step) + "_ep" +
                           std::to_string(t.episode) + ".json");
  }
}

std::string BestCheckpoint(const std::string& run_path) {
  const std::string file = run_path + "/eval.csv";
  const CsvColumns csv = ReadCsvColumns(
      file, {"step", "success", "success_final", "final_distance"}, "run's evaluations", {"step"});
  std::string best;
  double best_final = -1.0, best_success = -1.0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t row = 0; row < csv.rows(); ++row) {
    const double step_value = csv.values[0][row];
    if (!(step_value >= 0.0 && step_value <= 1e15 && step_value == std::floor(step_value))) {
      throw Error(Location{file, csv.lines[row], csv.columns[0][row], "step"},
                  "expected a whole number of env steps");
    }
    const int64_t step = static_cast<int64_t>(step_value);
    const double success = csv.values[1][row], final_success = csv.values[2][row],
                 distance = csv.values[3][row];
    const std::string path = run_path + "/checkpoints/step_" + Padded(step) + ".ckpt";
    if (!std::filesystem::exists(path)) continue;
    const bool better =
        final_success > best_final ||
        (final_success == best_final &&
         (success > best_success || (success == best_success && distance <= best_distance)));
    if (better) {
      best = path;
      best_final = final_success;
      best_success = success;
      best_distance = distance;
    }
  }
  if (best.empty()) {
    throw Error(Location{file, 0, 0, ""},
                "no numbered checkpoint at an evaluated step (checkpoints/step_N.ckpt are written "
                "every checkpoint_every steps)");
  }
  return best;
}

std::string ResolveCheckpoint(const std::string& run_path, const std::string& option) {
  if (option.empty()) return run_path + "/checkpoints/latest.ckpt";
  if (option == "best") return BestCheckpoint(run_path);
  return option;
}

BrhpoConfig ReadRunConfig(const std::string& run) {
  if (!fs::is_directory(run)) throw Error(Location{run, 0, 0, ""}, "no such run directory");
  const std::string path = (fs::path(run) / "config.txt").string();
  if (!fs::exists(path))
    throw Error(Location{run, 0, 0, ""}, "not a run directory (no config.txt)");
  // A key missing from an older config.txt takes the value it had before the key existed:
  // the paper's (every key that predates the presets is written in every config.txt). Resume,
  // eval, render and plot all read a run this way.
  BrhpoConfig config;
  ApplyPreset(&config, "paper");
  ApplyConfigFile(&config, path);
  return config;
}

namespace {

// Every *.json trajectory of <run>/trajectories/, in file-name order.
std::vector<Trajectory> ReadAllRecorded(const fs::path& dir) {
  if (!fs::is_directory(dir)) {
    throw Error(Location{dir.string(), 0, 0, ""},
                "no recorded trajectories (train records them at each evaluation)");
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<Trajectory> all;
  for (const std::string& f : files) all.push_back(ReadTrajectory(f));
  if (all.empty()) throw Error(Location{dir.string(), 0, 0, ""}, "no *.json trajectories");
  return all;
}

}  // namespace

std::vector<Trajectory> ReadRecordedTrajectoriesBetween(const std::string& run, int64_t from,
                                                        int64_t to) {
  const fs::path dir = fs::path(run) / "trajectories";
  std::vector<Trajectory> picked;
  for (Trajectory& t : ReadAllRecorded(dir)) {
    if (t.train_step >= from && (to < 0 || t.train_step <= to)) picked.push_back(std::move(t));
  }
  if (picked.empty()) {
    throw Error(Location{dir.string(), 0, 0, "--from"},
                "no trajectory recorded at steps " + std::to_string(from) + " to " +
                    (to < 0 ? std::string("the end") : std::to_string(to)));
  }
  std::stable_sort(picked.begin(), picked.end(), [](const Trajectory& x, const Trajectory& y) {
    return x.train_step != y.train_step ? x.train_step < y.train_step : x.episode < y.episode;
  });
  return picked;
}

std::vector<Trajectory> ReadRecordedTrajectories(const std::string& run, int64_t step,
                                                 int episodes) {
  const fs::path dir = fs::path(run) / "trajectories";
  std::vector<Trajectory> all = ReadAllRecorded(dir);
  int64_t chosen = step;
  if (chosen < 0) {
    for (const Trajectory& t : all) chosen = std::max(chosen, t.train_step);
  }
  std::vector<Trajectory> picked;
  for (Trajectory& t : all) {
    if (t.train_step == chosen) picked.push_back(std::move(t));
  }
  if (picked.empty()) {
    throw Error(Location{dir.string(), 0, 0, "--step"},
                "no trajectory recorded at step " + std::to_string(step));
  }
  std::sort(picked.begin(), picked.end(),
            [](const Trajectory& x, const Trajectory& y) { return x.episode < y.episode; });
  if (episodes > 0 && static_cast<int>(picked.size()) > episodes) picked.resize(episodes);
  return picked;
}

EvalLog FindEvalLog(const std::string& path) {
  EvalLog log;
  log.eval_csv = path;
  if (fs::is_directory(path)) {
    log.eval_csv = (fs::path(path) / "eval.csv").string();
    if (!fs::exists(log.eval_csv)) {
      throw Error(Location{path, 0, 0, ""}, "no eval.csv (is this a run directory?)");
    }
    if (fs::exists(fs::path(path) / "config.txt")) {
      const BrhpoConfig config = ReadRunConfig(path);
      log.world = fs::path(config.world).stem().string();
      log.algo = AlgoName(config.algo);
      log.config = ConfigValuesRead(config);
      return log;
    }
  } else if (!fs::exists(path)) {
    throw Error(Location{path, 0, 0, ""}, "no such run directory or eval.csv file");
  }
  log.world = fs::path(path).lexically_normal().string();
  return log;
}

std::string RunDirectory::LatestCheckpoint() const { return ResolveCheckpoint(path_, ""); }

namespace {

std::string PreviousCheckpointIn(const std::string& run_path) {
  return run_path + "/checkpoints/previous.ckpt";
}

// dst becomes the file src (a hard link, or a copy where the file system has none), atomically:
// through dst.tmp.<pid>, which Resume's clean-up removes should the process die in between.
void LinkOver(const std::string& src, const std::string& dst) {
  const std::string tmp = dst + ".tmp." + std::to_string(::getpid());
  std::error_code ec;
  fs::remove(tmp, ec);
  ec.clear();
  fs::create_hard_link(src, tmp, ec);
  if (ec) {
    ec.clear();
    fs::copy_file(src, tmp, fs::copy_options::overwrite_existing, ec);
  }
  if (!ec) fs::rename(tmp, dst, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error(Location{dst, 0, 0, ""}, "cannot link or copy " + src + " to it: " + ec.message());
  }
}

}  // namespace

std::string RunDirectory::PreviousCheckpoint() const { return PreviousCheckpointIn(path_); }

void RunDirectory::AdoptAsLatest(const std::string& checkpoint_path) const {
  if (fs::path(checkpoint_path) == fs::path(LatestCheckpoint())) return;
  LinkOver(checkpoint_path, LatestCheckpoint());
}

std::string RunDirectory::SaveCheckpoint(const Trainer& trainer, double wall_s,
                                         bool numbered) const {
  const auto with_run_section = [&](Checkpoint* c) {
    SectionWriter w;
    w.F64(wall_s);
    c->Put("run", w.Take());
  };
  // The full state first. The file it replaces stays as previous.ckpt, a hard link (no copy;
  // a copy where the file system has none), so a damaged latest.ckpt still leaves a resume
  // point one checkpoint back; a failed write leaves both as they were.
  const std::string latest = LatestCheckpoint();
  {
    Checkpoint full;
    trainer.Save(&full);
    with_run_section(&full);
    std::error_code ec;
    if (fs::exists(latest, ec)) LinkOver(latest, PreviousCheckpoint());
    full.Save(latest);
  }
  if (!numbered) return latest;
  // The numbered snapshot: the policy without the replays (for eval, render and `best`; a
  // fraction of the size of a full state late in a run).
  Checkpoint snapshot;
  trainer.Save(&snapshot, /*with_replay=*/false);
  with_run_section(&snapshot);
  const std::string path = path_ + "/checkpoints/step_" + Padded(trainer.env_steps()) + ".ckpt";
  snapshot.Save(path);
  return path;
}

ResumePoint FindResumePoint(const std::string& run_path) {
  ResumePoint point;
  std::vector<std::string> candidates = {ResolveCheckpoint(run_path, ""),
                                         PreviousCheckpointIn(run_path)};
  std::vector<std::string> numbered;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(run_path) / "checkpoints", ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() == 19 && name.rfind("step_", 0) == 0 &&
        name.compare(name.size() - 5, 5, ".ckpt") == 0) {
      numbered.push_back(e.path().string());
    }
  }
  std::sort(numbered.rbegin(), numbered.rend());  // zero-padded: newest first
  candidates.insert(candidates.end(), numbered.begin(), numbered.end());
  for (const std::string& path : candidates) {
    if (!fs::exists(path)) {
      point.skipped.push_back(Error(Location{path, 0, 0, ""}, "missing").what());
      continue;
    }
    try {
      Checkpoint c = Checkpoint::Load(path);
      if (!BrhpoAgent::HasReplays(c)) {
        // A numbered snapshot of the policy (since 2026-12-23); older runs' numbered files
        // hold the full state and are resume points.
        point.skipped.push_back(
            Error(Location{path, 0, 0, ""}, "a policy snapshot without the replays").what());
        continue;
      }
      point.checkpoint = std::move(c);
      point.path = path;
      return point;
    } catch (const Error& e) {
      point.skipped.push_back(e.what());
    }
  }
  std::string why;
  for (const std::string& s : point.skipped) why += "\n  " + s;
  throw Error(Location{run_path, 0, 0, ""},
              "no intact checkpoint to resume from (start the run again without --resume):" + why);
}

double RunDirectory::Resume(Trainer* trainer, const std::string& checkpoint_path) {
  return Resume(trainer, Checkpoint::Load(checkpoint_path));
}

double RunDirectory::Resume(Trainer* trainer, const Checkpoint& ckpt) {
  trainer->Load(ckpt);
  double wall_s = 0;
  if (ckpt.Has("run")) {
    SectionReader r(ckpt, "run");
    wall_s = r.F64();
  }
  train_csv_.close();
  eval_csv_.close();
  // What an interrupted WriteFileAtomically left ("<file>.tmp.<pid>"); the lock says no other
  // writer is alive.
  std::error_code ec;
  for (const fs::path& folder : {fs::path(path_), fs::path(path_) / "checkpoints"}) {
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      if (e.path().filename().string().find(".tmp.") != std::string::npos) {
        fs::remove(e.path(), ec);
      }
    }
  }
  TruncateCsv(path_ + "/train.csv", trainer->env_steps(), kTrainColumns);
  TruncateCsv(path_ + "/eval.csv", trainer->env_steps(), kEvalColumns);
  OpenCsvs();
  return wall_s;
}

TrainLoopResult TrainInRunDirectory(Trainer* trainer, RunDirectory* dir,
                                    const TrainLoopOptions& options, double wall_s_before) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const auto wall = [&] {
    return wall_s_before + std::chrono::duration<double>(Clock::now() - start).count();
  };
  TrainLoopResult result;
  double next_progress = options.progress_seconds;
  int64_t rate_steps = trainer->env_steps();
  double rate_time = wall();
  double steps_per_s = 0;
  while (trainer->Step()) {
    if (options.progress && (trainer->env_steps() & 63) == 0 &&
        wall() - wall_s_before >= next_progress) {
      options.progress(*trainer, wall());
      next_progress += options.progress_seconds;
    }
    if (!trainer->episode_finished()) continue;
    // Episode end: metrics, evaluation, checkpoints; a stop request is honoured here.
    const double now = wall();
    if (now > rate_time) steps_per_s = (trainer->env_steps() - rate_steps) / (now - rate_time);
    rate_steps = trainer->env_steps();
    rate_time = now;
    dir->AppendTrain(trainer->last_episode(), now, steps_per_s);
    if (trainer->eval_finished()) {
      dir->AppendEval(trainer->last_eval(), now);
      dir->WriteTrajectories(trainer->last_eval());
    }
    if (options.on_episode) options.on_episode(*trainer);
    const bool stopping = options.stop != nullptr && options.stop->load();
    if (trainer->checkpoint_due() || stopping || trainer->done()) {
      result.last_checkpoint = dir->SaveCheckpoint(*trainer, wall(), trainer->checkpoint_due());
    }
    if (stopping && !trainer->done()) {
      result.interrupted = true;
      break;
    }
  }
  if (!result.interrupted && result.last_checkpoint.empty()) {
    // A resumed run that was already done: still leave a checkpoint behind.
    result.last_checkpoint = dir->SaveCheckpoint(*trainer, wall(), false);
  }
  result.wall_s = wall();
  if (options.progress) options.progress(*trainer, result.wall_s);
  return result;
}

}  // namespace brhpo
