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

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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

}  // namespace

LocalRunSummary RunSweepLocally(const Sweep& sweep, const LocalRunOptions& options) {
  if (options.jobs < 1) throw Error(Location{"", 0, 0, "--jobs"}, "must be at least 1");
  if (::access(options.binary.c_str(), X_OK) != 0) {
    throw Error(Location{options.binary, 0, 0, ""}, "not an executable brhpo binary");
  }
  std::error_code ec;
  fs::create_directories(sweep.LogDir(), ec);
  if (ec) throw Error(Location{sweep.LogDir(), 0, 0, ""}, "cannot create: " + ec.message());

  // ---- What each run needs: probe them all once.
  enum class Todo { kSkip, kBusy, kFresh, kResume };
  const size_t n = sweep.runs.size();
  std::vector<Todo> todo(n);
  std::vector<int64_t> step(n, 0);
  LocalRunSummary summary;
  std::vector<bool> done(n, false), failed(n, false);
  for (size_t i = 0; i < n; ++i) {
    const PlannedRun& r = sweep.runs[i];
    const RunStatus s = ProbeRun(r.dir, r.steps);
    step[i] = s.step;
    switch (s.state) {
      case RunState::kDone:
        todo[i] = Todo::kSkip;
        done[i] = true;
        break;
      case RunState::kRunning:
        todo[i] = Todo::kBusy;
        ++summary.busy_elsewhere;
        break;
      case RunState::kInterrupted:
      case RunState::kFailed:
        todo[i] = HasCheckpoint(r.dir) ? Todo::kResume : Todo::kFresh;
        break;
      case RunState::kPending:
      case RunState::kBroken:
        todo[i] = Todo::kFresh;
        break;
    }
  }

  // ---- Signals: remembered here, forwarded to the children in the loop.
  g_signal.store(0);
  g_signal_count.store(0);
  struct sigaction action {
  }, old_int{}, old_term{};
  action.sa_handler = OnRunnerSignal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &old_int);
  ::sigaction(SIGTERM, &action, &old_term);

  auto progress_of = [&]() {
    int64_t sum = 0;
    for (size_t i = 0; i < n; ++i) {
      sum += done[i] ? sweep.runs[i].steps : std::min(step[i], sweep.runs[i].steps);
    }
    return sum;
  };
  const double start = Now();
  const int64_t start_steps = progress_of();
  int64_t total_steps = 0;
  for (const PlannedRun& r : sweep.runs) total_steps += r.steps;

  std::vector<Slot> slots;
  size_t next = 0;
  int forwarded = 0;  // signals forwarded so far
  double last_print = -1e9;
  std::string last_line;
  auto print = [&](bool force) {
    int n_done = 0, n_failed = 0;
    for (size_t i = 0; i < n; ++i) {
      n_done += done[i] ? 1 : 0;
      n_failed += failed[i] ? 1 : 0;
    }
    size_t queued = 0;
    for (size_t i = next; i < n; ++i) queued += todo[i] == Todo::kFresh || todo[i] == Todo::kResume;
    const double elapsed = Now() - start;
    const int64_t now_steps = progress_of();
    const double rate = elapsed > 0 ? (now_steps - start_steps) / elapsed : 0;
    // The counts decide whether this is news; the rate and ETA alone do not.
    char counts[160];
    std::snprintf(counts, sizeof(counts),
                  "[sweep] %d/%zu done, %zu running, %d failed, %zu queued%s", n_done, n,
                  slots.size(), n_failed, queued,
                  summary.busy_elsewhere > 0
                      ? (", " + std::to_string(summary.busy_elsewhere) + " busy elsewhere").c_str()
                      : "");
    if (!force && counts == last_line && Now() - last_print < options.progress_seconds) return;
    char line[256];
    std::snprintf(line, sizeof(line), "%s; %.0f steps/s; ETA %s", counts, rate,
                  rate > 0 ? FormatDuration((total_steps - now_steps) / rate).c_str() : "?");
    if (options.rewrite_line) {
      std::fprintf(options.out, "\r%-110s", line);
    } else {
      std::fprintf(options.out, "%s\n", line);
    }
    std::fflush(options.out);
    last_line = counts;
    last_print = Now();
  };

  // ---- The loop: fill free slots, reap children, forward signals, print the summary.
  while (true) {
    const int sig = g_signal.load();
    if (sig != 0 && forwarded == 0) {
      summary.signal = sig;
      for (const Slot& s : slots) ::kill(s.pid, SIGTERM);  // they checkpoint and exit
      forwarded = 1;
      if (!options.rewrite_line) {
        std::fprintf(options.out, "[sweep] %s: stopping %zu run(s) at their next checkpoint\n",
                     strsignal(sig), slots.size());
      }
    }
    while (summary.signal == 0 && slots.size() < static_cast<size_t>(options.jobs) && next < n) {
      const size_t i = next++;
      if (todo[i] != Todo::kFresh && todo[i] != Todo::kResume) continue;
      const PlannedRun& r = sweep.runs[i];
      // Probe again: another process may have taken or finished it meanwhile.
      const RunStatus s = ProbeRun(r.dir, r.steps);
      if (s.state == RunState::kDone) {
        done[i] = true;
        continue;
      }
      if (s.state == RunState::kRunning) {
        ++summary.busy_elsewhere;
        continue;
      }
      std::vector<std::string> args;
      if (HasCheckpoint(r.dir)) {
        args = r.ResumeArgs();
      } else {
        fs::remove_all(r.dir, ec);  // a run killed before its first checkpoint: start afresh
        args = r.TrainArgs();
      }
      fs::remove(sweep.LogDir() + "/" + r.name + ".exit", ec);
      slots.push_back({i, Launch(options.binary, args, sweep.LogPath(r))});
      print(true);
    }
    // Reap.
    for (size_t k = 0; k < slots.size();) {
      int status = 0;
      const pid_t got = ::waitpid(slots[k].pid, &status, WNOHANG);
      if (got == 0) {
        ++k;
        continue;
      }
      const size_t i = slots[k].run;
      const PlannedRun& r = sweep.runs[i];
      const int code = got < 0               ? 1
                       : WIFEXITED(status)   ? WEXITSTATUS(status)
                       : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                             : 1;
      std::ofstream(sweep.LogDir() + "/" + r.name + ".exit") << code << "\n";
      step[i] = std::max(LastStepOf(r.dir + "/train.csv"), LastStepOf(r.dir + "/eval.csv"));
      if (LastStepOf(r.dir + "/eval.csv") >= r.steps) {
        done[i] = true;
      } else if (code != 0) {
        failed[i] = true;
        summary.failed_logs.push_back(sweep.LogPath(r));
      } else {
        ++summary.interrupted;  // stopped by a signal with its checkpoint written
      }
      slots.erase(slots.begin() + static_cast<std::ptrdiff_t>(k));
      print(true);
    }
    if (slots.empty() && (summary.signal != 0 || next >= n)) break;
    // A second signal while children finish: forward it too (they leave at once).
    if (forwarded == 1 && g_signal_count.load() >= 2) {
      for (const Slot& s : slots) ::kill(s.pid, SIGTERM);
      forwarded = 2;
    }
    for (const Slot& s : slots) {
      const PlannedRun& r = sweep.runs[s.run];
      step[s.run] = std::max(step[s.run], LastStepOf(r.dir + "/train.csv"));
    }
    print(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (options.rewrite_line) std::fprintf(options.out, "\n");
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);

  for (size_t i = 0; i < n; ++i) {
    summary.done += done[i] ? 1 : 0;
    summary.failed += failed[i] ? 1 : 0;
  }
  if (summary.signal != 0) {
    for (size_t i = next; i < n; ++i) {
      summary.not_started += todo[i] == Todo::kFresh || todo[i] == Todo::kResume;
    }
  }
  return summary;
}

}  // namespace brhpo::experiments
