// A sweep: worlds x algos x seeds x a grid of --set values, each cell one `brhpo train` run
// with a run directory of a deterministic name. The file format (YAML) is documented in
// experiments/README.md; a bad file throws brhpo::Error naming the file, line, column and field.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace brhpo::experiments {

// One cell of the sweep: what `brhpo train` is told.
struct PlannedRun {
  std::string name;   // <world>-<algo>[-<key>=<value>...]-s<seed>, unique within the sweep
  std::string dir;    // <out>/<name>
  std::string world;  // as the file gives it (a name or a path to a world file)
  std::string algo;
  uint64_t seed = 0;
  int64_t steps = 0;                                      // the budget, env steps
  std::vector<std::pair<std::string, std::string>> sets;  // --set key=value, in order

  // `train --world W --algo A --seed S --steps N --set k=v ... --out DIR` (no program name).
  std::vector<std::string> TrainArgs() const;
  // `train --resume DIR --steps N`.
  std::vector<std::string> ResumeArgs() const;
};

// What an sbatch script asks for (the file's `slurm:` block).
struct SlurmOptions {
  std::string partition;           // empty: the cluster's default
  std::string account;             // empty: none
  std::string time;                // per task, Slurm's format ("2-00:00:00"); empty: the default
  std::string mem;                 // per task, e.g. "8G"; empty: the default
  int cpus_per_task = 2;           // the trainer's two update threads
  int signal_seconds = 300;        // SIGTERM this long before the time limit (the checkpoint)
  int max_parallel = 0;            // array throttle (%N); 0: no limit
  std::vector<std::string> extra;  // more #SBATCH lines, as given ("--qos=long")
};

struct Sweep {
  std::string file;  // the sweep file as given
  std::string name;  // the file's `name`, else its stem (the Slurm job name)
  std::string out;   // the output root: run directories and logs/
  std::vector<PlannedRun> runs;
  SlurmOptions slurm;

  std::string LogDir() const { return out + "/logs"; }
  std::string LogPath(const PlannedRun& run) const { return LogDir() + "/" + run.name + ".log"; }
};

// Checks the sweep layer cannot make itself (the app passes the trainer's own): a world name
// or file that does not load, an algorithm or a `--set` key or value the trainer refuses. Each
// throws brhpo::Error at the location given.
struct SweepChecks {
  std::function<void(const std::string& world, const Location& where)> world;
  std::function<void(const std::string& key, const std::string& value, const Location& where)>
      setting;  // also called with key "algo" for each algorithm
};

// Reads a sweep file. out_override, when not empty, replaces the file's `out`. Throws
// brhpo::Error located at file:line:column and the field on any problem: not YAML, an unknown
// or duplicate key (with a did-you-mean), a value of the wrong kind, an empty list, a duplicate
// seed, two cells with the same run name, or what `checks` refuses.
Sweep LoadSweep(const std::string& path, const std::string& out_override = "",
                const SweepChecks& checks = {});
Sweep LoadSweepFromString(const std::string& text, const std::string& file_name,
                          const std::string& out_override = "", const SweepChecks& checks = {});

}  // namespace brhpo::experiments
