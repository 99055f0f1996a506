#include "experiments/slurm.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "common/error.h"

namespace brhpo::experiments {
namespace {

namespace fs = std::filesystem;

// A word for the shell: single-quoted, with ' written as '\''.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string Absolute(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal().string();
}

// Runs argv (no shell), returns its exit code and what it printed (stdout and stderr).
int Capture(const std::vector<std::string>& argv, std::string* output) {
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::dup2(pipe_fd[1], 1);
    ::dup2(pipe_fd[1], 2);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    std::vector<std::string> copy = argv;
    std::vector<char*> args;
    for (std::string& a : copy) args.push_back(a.data());
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  std::array<char, 4096> buf;
  ssize_t got;
  while ((got = ::read(pipe_fd[0], buf.data(), buf.size())) > 0) {
    output->append(buf.data(), static_cast<size_t>(got));
  }
  ::close(pipe_fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string TrimEnd(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::string SlurmScriptPath(const Sweep& sweep) { return sweep.out + "/" + sweep.name + ".sbatch"; }

std::string SlurmScript(const Sweep& sweep, const std::string& binary) {
  const SlurmOptions& o = sweep.slurm;
  const size_t n = sweep.runs.size();
  std::ostringstream s;
  s << "#!/bin/bash\n";
  s << "# brhpo sweep '" << sweep.name << "' (" << sweep.file << "): " << n
    << " runs, one array task each, in the order of `brhpo sweep plan`.\n";
  s << "# Written by `brhpo sweep slurm`; submit with sbatch (or `brhpo sweep slurm --submit`).\n";
  s << "# A task resumes its run from its checkpoint when it has one (a requeued or preempted "
       "task\n";
  s << "# continues where it stopped); SIGTERM, sent " << o.signal_seconds
    << " s before the time limit, makes brhpo train\n";
  s << "# checkpoint at the end of its episode and exit.\n";
  s << "#SBATCH --job-name=" << sweep.name << "\n";
  s << "#SBATCH --array=0-" << (n == 0 ? 0 : n - 1);
  if (o.max_parallel > 0) s << "%" << o.max_parallel;
  s << "\n";
  s << "#SBATCH --output=" << Absolute(sweep.LogDir()) << "/slurm-%A_%a.log\n";
  s << "#SBATCH --open-mode=append\n";
  s << "#SBATCH --requeue\n";
  s << "#SBATCH --signal=B:TERM@" << o.signal_seconds << "\n";
  s << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n";
  s << "#SBATCH --ntasks=1\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  for (const std::string& e : o.extra) s << "#SBATCH " << e << "\n";
  s << "set -u\n";
  s << "brhpo=" << Quote(Absolute(binary)) << "\n";
  s << "case \"${SLURM_ARRAY_TASK_ID:?not a Slurm array task}\" in\n";
  for (size_t i = 0; i < n; ++i) {
    PlannedRun r = sweep.runs[i];
    r.dir = Absolute(r.dir);
    // A world file given by a relative path is made absolute too (a name stays a name).
    std::error_code ec;
    if (fs::is_regular_file(r.world, ec)) r.world = Absolute(r.world);
    s << "  " << i << ")\n";
    s << "    run=" << Quote(r.dir) << " steps=" << r.steps << "\n";
    s << "    fresh=(";
    const std::vector<std::string> args = r.TrainArgs();
    for (size_t k = 0; k < args.size(); ++k) s << (k ? " " : "") << Quote(args[k]);
    s << ") ;;\n";
  }
  s << "  *) echo \"no run for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n";
  s << "esac\n";
  s << "echo \"== $(date -u +%FT%TZ) task $SLURM_ARRAY_TASK_ID of job ${SLURM_ARRAY_JOB_ID:-?} on "
       "$(hostname), restart ${SLURM_RESTART_COUNT:-0}: $run\"\n";
  s << "last=$(tail -n 1 \"$run/eval.csv\" 2> /dev/null | cut -d, -f1)\n";
  s << "if [ \"$last\" -ge \"$steps\" ] 2> /dev/null; then\n";
  s << "  echo \"done already: evaluated at step $last of $steps\"\n";
  s << "  exit 0\n";
  s << "fi\n";
  s << "if [ -e \"$run/.lock\" ] && ! flock -n \"$run/.lock\" true; then\n";
  s << "  echo \"another process is writing $run\" >&2\n";
  s << "  exit 1\n";
  s << "fi\n";
  s << "if ls \"$run\"/checkpoints/*.ckpt > /dev/null 2>&1; then\n";
  s << "  exec \"$brhpo\" train --resume \"$run\" --steps \"$steps\"\n";
  s << "fi\n";
  s << "rm -rf \"$run\"  # no checkpoint yet: start afresh\n";
  s << "mkdir -p \"$(dirname \"$run\")\"\n";
  s << "exec \"$brhpo\" \"${fresh[@]}\"\n";
  return s.str();
}

std::string FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

std::string SubmitScript(const std::string& script_path) {
  const std::string sbatch = FindOnPath("sbatch");
  if (sbatch.empty()) {
    throw Error("sweep: no sbatch on PATH (is this a Slurm login node?); the script is " +
                script_path);
  }
  std::string output;
  const int code = Capture({sbatch, "--parsable", script_path}, &output);
  output = TrimEnd(output);
  if (code != 0) {
    throw Error(Location{script_path, 0, 0, ""},
                "sbatch failed (exit " + std::to_string(code) + "): " + output);
  }
  // --parsable prints "jobid" or "jobid;cluster" (after any warnings, on the last line).
  const size_t nl = output.rfind('\n');
  std::string id = nl == std::string::npos ? output : output.substr(nl + 1);
  id = id.substr(0, id.find(';'));
  return id;
}

std::vector<QueuedTask> ParseSqueue(const std::string& text) {
  std::vector<QueuedTask> out;
  std::stringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    line = TrimEnd(line);
    const size_t bar = line.find('|');
    if (bar == std::string::npos) continue;
    const std::string id = line.substr(0, bar), state = line.substr(bar + 1);
    const size_t us = id.find('_');
    if (us == std::string::npos) continue;
    const std::string job = id.substr(0, us);
    std::string tasks = id.substr(us + 1);
    if (!tasks.empty() && tasks.front() == '[') {
      tasks = tasks.substr(
          1, tasks.find(']') == std::string::npos ? std::string::npos : tasks.find(']') - 1);
    }
    tasks = tasks.substr(0, tasks.find('%'));  // the throttle
    std::stringstream parts(tasks);
    std::string part;
    while (std::getline(parts, part, ',')) {
      try {
        const size_t dash = part.find('-');
        const int a = std::stoi(part.substr(0, dash));
        const int b = dash == std::string::npos ? a : std::stoi(part.substr(dash + 1));
        for (int i = a; i <= b && i - a < 100000; ++i) out.push_back({job, i, state});
      } catch (const std::exception&) {
        // not an array task: skipped
      }
    }
  }
  return out;
}

std::vector<QueuedTask> QueryQueue(const std::string& job_name, bool* ok, std::string* why) {
  *ok = false;
  const std::string squeue = FindOnPath("squeue");
  if (squeue.empty()) {
    *why = "no squeue on PATH";
    return {};
  }
  std::string output;
  const int code =
      Capture({squeue, "--noheader", "--array", "--name=" + job_name, "--format=%i|%T"}, &output);
  if (code != 0) {
    // Its last line says why (a client without a cluster prints several).
    const std::string text = TrimEnd(output);
    const size_t nl = text.rfind('\n');
    *why = "squeue failed: " + (nl == std::string::npos ? text : text.substr(nl + 1));
    return {};
  }
  *ok = true;
  return ParseSqueue(output);
}

}  // namespace brhpo::experiments
