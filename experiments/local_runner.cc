#include "experiments/local_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/clock.h"
#include "common/error.h"
#include "common/text.h"
#include "experiments/run_state.h"

namespace brhpo::experiments {
namespace {

namespace fs = std::filesystem;

std::atomic<int> g_signal{0};
std::atomic<int> g_signal_count{0};
extern "C" void OnRunnerSignal(int sig) {
  g_signal.store(sig);
  g_signal_count.fetch_add(1);
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string JoinArgs(const std::vector<std::string>& args) {
  std::string out;
  for (const std::string& a : args) out += (out.empty() ? "" : " ") + a;
  return out;
}

// Starts `binary args...` in a process group of its own, stdout and stderr appended to log.
pid_t Launch(const std::string& binary, const std::vector<std::string>& args,
             const std::string& log) {
  {
    std::ofstream header(log, std::ios::app);
    header << "== " << UtcNow() << " brhpo " << JoinArgs(args) << "\n";
  }
  std::vector<char*> argv;
  std::string argv0 = binary;
  argv.push_back(argv0.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("sweep: cannot start a process: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (null >= 0) ::dup2(null, 0);
    ::execv(binary.c_str(), argv.data());
    const std::string msg = "sweep: cannot run " + binary + ": " + std::strerror(errno) + "\n";
    if (::write(2, msg.data(), msg.size()) < 0) {
    }
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so no signal can reach it before it is set
  return pid;
}

struct Slot {
  size_t run = 0;  // index into sweep.runs
  pid_t pid = -1;
};

// What the runner does with a run, decided by its first probe.
enum class Todo { kSkip, kBusy, kFresh, kResume };

// One `brhpo sweep run`: what each run needs, the children running, the signals received and
// the progress line. Run() is the whole of it, once.
class LocalRunner {
 public:
  LocalRunner(const Sweep& sweep, const LocalRunOptions& options)
      : sweep_(sweep),
        options_(options),
        n_(sweep.runs.size()),
        todo_(n_),
        step_(n_, 0),
        done_(n_, false),
        failed_(n_, false) {}

  LocalRunSummary Run();

 private:
  // A run still to start (fresh or resumed).
  bool Queued(size_t i) const { return todo_[i] == Todo::kFresh || todo_[i] == Todo::kResume; }
  void ProbeAll();
  void InstallSignalHandlers();
  void RestoreSignalHandlers();
  int64_t Progress() const;  // env steps done over all runs
  void Print(bool force);
  void FillSlots();
  void Reap();
  void Finish();

  const Sweep& sweep_;
  const LocalRunOptions& options_;
  const size_t n_;
  std::vector<Todo> todo_;
  std::vector<int64_t> step_;        // the last step each run is known to have reached
  std::vector<bool> done_, failed_;  // (runs)
  LocalRunSummary summary_;
  std::vector<Slot> slots_;  // the children running
  size_t next_ = 0;          // the next run to consider starting
  int forwarded_ = 0;        // signals forwarded so far
  struct sigaction old_int_ {
  }, old_term_{};
  double start_ = 0;
  int64_t start_steps_ = 0, total_steps_ = 0;
  double last_print_ = -1e9;
  std::string last_line_;
};

LocalRunSummary LocalRunner::Run() {
  ProbeAll();
  InstallSignalHandlers();
  start_ = SteadySeconds();
  start_steps_ = Progress();
  for (const PlannedRun& r : sweep_.runs) total_steps_ += r.steps;

  // ---- The loop: fill free slots, reap children, forward signals, print the summary.
  while (true) {
    const int sig = g_signal.load();
    if (sig != 0 && forwarded_ == 0) {
      summary_.signal = sig;
      for (const Slot& s : slots_) ::kill(s.pid, SIGTERM);  // they checkpoint and exit
      forwarded_ = 1;
      if (!options_.rewrite_line) {
        std::fprintf(options_.out, "[sweep] %s: stopping %zu run(s) at their next checkpoint\n",
                     strsignal(sig), slots_.size());
      }
    }
    FillSlots();
    Reap();
    if (slots_.empty() && (summary_.signal != 0 || next_ >= n_)) break;
    // A second signal while children finish: forward it too (they leave at once).
    if (forwarded_ == 1 && g_signal_count.load() >= 2) {
      for (const Slot& s : slots_) ::kill(s.pid, SIGTERM);
      forwarded_ = 2;
    }
    for (const Slot& s : slots_) {
      const PlannedRun& r = sweep_.runs[s.run];
      step_[s.run] = std::max(step_[s.run], LastStepOf(r.dir + "/train.csv"));
    }
    Print(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (options_.rewrite_line) std::fprintf(options_.out, "\n");
  RestoreSignalHandlers();
  Finish();
  return summary_;
}

// ---- What each run needs: probe them all once.
void LocalRunner::ProbeAll() {
  for (size_t i = 0; i < n_; ++i) {
    const PlannedRun& r = sweep_.runs[i];
    const RunStatus s = ProbeRun(r.dir, r.steps);
    step_[i] = s.step;
    switch (s.state) {
      case RunState::kDone:
        todo_[i] = Todo::kSkip;
        done_[i] = true;
        break;
      case RunState::kRunning:
        todo_[i] = Todo::kBusy;
        ++summary_.busy_elsewhere;
        break;
      case RunState::kInterrupted:
      case RunState::kFailed:
        todo_[i] = HasCheckpoint(r.dir) ? Todo::kResume : Todo::kFresh;
        break;
      case RunState::kPending:
      case RunState::kBroken:
        todo_[i] = Todo::kFresh;
        break;
    }
  }
}

// ---- Signals: remembered here, forwarded to the children in the loop.
void LocalRunner::InstallSignalHandlers() {
  g_signal.store(0);
  g_signal_count.store(0);
  struct sigaction action {};
  action.sa_handler = OnRunnerSignal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &old_int_);
  ::sigaction(SIGTERM, &action, &old_term_);
}

void LocalRunner::RestoreSignalHandlers() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

int64_t LocalRunner::Progress() const {
  int64_t sum = 0;
  for (size_t i = 0; i < n_; ++i) {
    sum += done_[i] ? sweep_.runs[i].steps : std::min(step_[i], sweep_.runs[i].steps);
  }
  return sum;
}

// The summary line: on every change of the counts (or `force`), else every progress_seconds.
void LocalRunner::Print(bool force) {
  int n_done = 0, n_failed = 0;
  for (size_t i = 0; i < n_; ++i) {
    n_done += done_[i] ? 1 : 0;
    n_failed += failed_[i] ? 1 : 0;
  }
  size_t queued = 0;
  for (size_t i = next_; i < n_; ++i) queued += Queued(i);
  const double elapsed = SteadySeconds() - start_;
  const int64_t now_steps = Progress();
  const double rate = elapsed > 0 ? (now_steps - start_steps_) / elapsed : 0;
  // The counts decide whether this is news; the rate and ETA alone do not.
  char counts[160];
  std::snprintf(counts, sizeof(counts), "[sweep] %d/%zu done, %zu running, %d failed, %zu queued%s",
                n_done, n_, slots_.size(), n_failed, queued,
                summary_.busy_elsewhere > 0
                    ? (", " + std::to_string(summary_.busy_elsewhere) + " busy elsewhere").c_str()
                    : "");
  if (!force && counts == last_line_ && SteadySeconds() - last_print_ < options_.progress_seconds)
    return;
  char line[256];
  std::snprintf(line, sizeof(line), "%s; %.0f steps/s; ETA %s", counts, rate,
                rate > 0 ? FormatDuration((total_steps_ - now_steps) / rate).c_str() : "?");
  if (options_.rewrite_line) {
    std::fprintf(options_.out, "\r%-110s", line);
  } else {
    std::fprintf(options_.out, "%s\n", line);
  }
  std::fflush(options_.out);
  last_line_ = counts;
  last_print_ = SteadySeconds();
}

// Starts queued runs while a slot is free (none after a signal).
void LocalRunner::FillSlots() {
  std::error_code ec;
  while (summary_.signal == 0 && slots_.size() < static_cast<size_t>(options_.jobs) && next_ < n_) {
    const size_t i = next_++;
    if (!Queued(i)) continue;
    const PlannedRun& r = sweep_.runs[i];
    // Probe again: another process may have taken or finished it meanwhile.
    const RunStatus s = ProbeRun(r.dir, r.steps);
    if (s.state == RunState::kDone) {
      done_[i] = true;
      continue;
    }
    if (s.state == RunState::kRunning) {
      ++summary_.busy_elsewhere;
      continue;
    }
    std::vector<std::string> args;
    if (HasCheckpoint(r.dir)) {
      args = r.ResumeArgs();
    } else {
      fs::remove_all(r.dir, ec);  // a run killed before its first checkpoint: start afresh
      args = r.TrainArgs();
    }
    fs::remove(sweep_.LogDir() + "/" + r.name + ".exit", ec);
    slots_.push_back({i, Launch(options_.binary, args, sweep_.LogPath(r))});
    Print(true);
  }
}

// Reaps the children that exited: their exit code file, and done, failed or interrupted.
void LocalRunner::Reap() {
  for (size_t k = 0; k < slots_.size();) {
    int status = 0;
    const pid_t got = ::waitpid(slots_[k].pid, &status, WNOHANG);
    if (got == 0) {
      ++k;
      continue;
    }
    const size_t i = slots_[k].run;
    const PlannedRun& r = sweep_.runs[i];
    const int code = got < 0               ? 1
                     : WIFEXITED(status)   ? WEXITSTATUS(status)
                     : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                           : 1;
    std::ofstream(sweep_.LogDir() + "/" + r.name + ".exit") << code << "\n";
    step_[i] = std::max(LastStepOf(r.dir + "/train.csv"), LastStepOf(r.dir + "/eval.csv"));
    if (LastStepOf(r.dir + "/eval.csv") >= r.steps) {
      done_[i] = true;
    } else if (code != 0) {
      failed_[i] = true;
      summary_.failed_logs.push_back(sweep_.LogPath(r));
    } else {
      ++summary_.interrupted;  // stopped by a signal with its checkpoint written
    }
    slots_.erase(slots_.begin() + static_cast<std::ptrdiff_t>(k));
    Print(true);
  }
}

// ---- The summary's counts.
void LocalRunner::Finish() {
  for (size_t i = 0; i < n_; ++i) {
    summary_.done += done_[i] ? 1 : 0;
    summary_.failed += failed_[i] ? 1 : 0;
  }
  if (summary_.signal != 0) {
    for (size_t i = next_; i < n_; ++i) summary_.not_started += Queued(i);
  }
}

}  // namespace

LocalRunSummary RunSweepLocally(const Sweep& sweep, const LocalRunOptions& options) {
  if (options.jobs < 1) throw Error(Location{"", 0, 0, "--jobs"}, "must be at least 1");
  if (::access(options.binary.c_str(), X_OK) != 0) {
    throw Error(Location{options.binary, 0, 0, ""}, "not an executable brhpo binary");
  }
  std::error_code ec;
  fs::create_directories(sweep.LogDir(), ec);
  if (ec) throw Error(Location{sweep.LogDir(), 0, 0, ""}, "cannot create: " + ec.message());
  return LocalRunner(sweep, options).Run();
}

}  // namespace brhpo::experiments
