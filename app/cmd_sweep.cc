// `brhpo sweep plan|run|slurm|status FILE`: argument parsing and wiring of experiments/ (the
// sweep file, the local runner, the Slurm job array) with the trainer's own checks of world
// names and config values.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "agent/brhpo/brhpo_config.h"
#include "app/commands.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "experiments/local_runner.h"
#include "experiments/slurm.h"
#include "experiments/sweep.h"
#include "experiments/sweep_status.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::app {
namespace {

namespace fs = std::filesystem;
namespace ex = brhpo::experiments;

struct SweepArgs {
  std::string file;
  std::string out;
  int jobs = 1;
  bool submit = false;
  std::string binary;
  bool no_squeue = false;
};

// The checks the sweep file gets from the trainer: worlds that load, algos and --set values
// that BrhpoConfig accepts; each error is located in the sweep file.
ex::SweepChecks TrainerChecks() {
  ex::SweepChecks checks;
  checks.world = [](const std::string& world, const Location& where) {
    try {
      LoadWorldByNameOrPath(world);
    } catch (const Error& e) {
      throw Error(where, "world '" + world + "' does not load: " + e.what());
    }
  };
  checks.setting = [](const std::string& key, const std::string& value, const Location& where) {
    BrhpoConfig c;
    SetConfigValue(&c, key, value, where);
  };
  return checks;
}

ex::Sweep Load(const SweepArgs& a) { return ex::LoadSweep(a.file, a.out, TrainerChecks()); }

// The running brhpo executable (what the runs run), unless --binary names another.
std::string Binary(const SweepArgs& a) {
  if (!a.binary.empty()) return fs::absolute(a.binary).string();
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("sweep: cannot find this brhpo's path (/proc/self/exe): " + ec.message());
  return self.string();
}

void RunPlan(const SweepArgs& a) { std::fputs(ex::FormatPlan(Load(a)).c_str(), stdout); }

void RunLocal(const SweepArgs& a) {
  const ex::Sweep sweep = Load(a);
  ex::LocalRunOptions o;
  o.jobs = a.jobs;
  o.binary = Binary(a);
  o.rewrite_line = isatty(fileno(stdout)) != 0;
  std::printf("sweep %s: %zu runs, %d at a time, into %s/\n", sweep.name.c_str(), sweep.runs.size(),
              a.jobs, sweep.out.c_str());
  std::fflush(stdout);
  const ex::LocalRunSummary s = ex::RunSweepLocally(sweep, o);
  for (const std::string& log : s.failed_logs) std::printf("failed: see %s\n", log.c_str());
  if (s.signal != 0) {
    std::printf(
        "stopped by %s: %d run(s) checkpointed, %d not started; run the same command "
        "to continue\n",
        strsignal(s.signal), s.interrupted, s.not_started);
    throw CommandExit{128 + s.signal};
  }
  std::printf(
      "sweep %s: %d of %zu runs done, %d failed%s\n", sweep.name.c_str(), s.done, sweep.runs.size(),
      s.failed,
      s.busy_elsewhere
          ? (", " + std::to_string(s.busy_elsewhere) + " written by another process").c_str()
          : "");
  if (s.failed > 0 || s.done < static_cast<int>(sweep.runs.size())) throw CommandExit{1};
}

void RunSlurm(const SweepArgs& a) {
  const ex::Sweep sweep = Load(a);
  std::error_code ec;
  fs::create_directories(sweep.LogDir(), ec);
  if (ec) throw Error(Location{sweep.LogDir(), 0, 0, ""}, "cannot create: " + ec.message());
  const std::string path = ex::SlurmScriptPath(sweep);
  WriteFileAtomically(path, ex::SlurmScript(sweep, Binary(a)));
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  std::printf("%s: %zu array tasks (sbatch %s)\n", path.c_str(), sweep.runs.size(), path.c_str());
  if (a.submit) {
    const std::string id = ex::SubmitScript(path);
    std::printf("submitted job %s (brhpo sweep status %s follows it)\n", id.c_str(),
                a.file.c_str());
  }
}

void RunSweepStatus(const SweepArgs& a) {
  const ex::Sweep sweep = Load(a);
  const ex::SweepStatus st = ex::GetSweepStatus(sweep, !a.no_squeue);
  std::fputs(ex::FormatStatus(sweep, st).c_str(), stdout);
}

CLI::App* AddSweepCommand(CLI::App* group, const char* name, const char* help,
                          std::shared_ptr<SweepArgs> args) {
  CLI::App* cmd = group->add_subcommand(name, help);
  cmd->add_option("file", args->file, "sweep file (YAML; experiments/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "output root (default: the file's out:)");
  return cmd;
}

}  // namespace

void RegisterSweepCommands(CLI::App& app) {
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Plan and run a sweep (worlds x algos x seeds x settings) locally or on Slurm");
  sweep->require_subcommand(1);
  auto args = std::make_shared<SweepArgs>();

  AddSweepCommand(sweep, "plan", "List the runs of a sweep file, one run directory each", args)
      ->callback([args] { RunPlan(*args); });

  CLI::App* run = AddSweepCommand(
      sweep, "run", "Run the sweep here: skip done runs, resume interrupted ones", args);
  run->add_option("--jobs,-j", args->jobs, "runs at once")->check(CLI::Range(1, 256));
  run->add_option("--binary", args->binary, "brhpo executable for the runs (default: this one)")
      ->check(CLI::ExistingFile);
  run->callback([args] { RunLocal(*args); });

  CLI::App* slurm = AddSweepCommand(
      sweep, "slurm", "Write an sbatch job-array script (one task per run) to <out>/<name>.sbatch",
      args);
  slurm->add_flag("--submit", args->submit, "submit it with sbatch and print the job id");
  slurm->add_option("--binary", args->binary, "brhpo executable for the tasks (default: this one)")
      ->check(CLI::ExistingFile);
  slurm->callback([args] { RunSlurm(*args); });

  CLI::App* status = AddSweepCommand(
      sweep, "status", "Where each run stands: its run directory, plus squeue when present", args);
  status->add_flag("--no-squeue", args->no_squeue, "do not ask squeue");
  status->callback([args] { RunSweepStatus(*args); });
}

}  // namespace brhpo::app
