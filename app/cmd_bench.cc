// brhpo bench NAME: runs one registered benchmark and prints its lines, or one JSON object.
#include <map>
#include <string>
#include <vector>

#include "app/commands.h"
#include "bench/bench.h"
#include "common/error.h"

namespace brhpo::app {

void RegisterBenchCommand(CLI::App& app) {
  bench::RegisterAllBenchmarks();
  std::string names;
  for (const auto& b : bench::All()) names += "\n  " + b.name + ": " + b.description;
  auto* cmd = app.add_subcommand("bench", "Run a benchmark (rates and ratios, not tests)." +
                                              (names.empty() ? "" : "\nBenchmarks:" + names));
  struct Args {
    std::string name;
    bench::Options options;
    std::vector<std::string> sets;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("name", args->name, "Benchmark to run")->required();
  cmd->add_flag("--json", args->options.json, "Print one JSON object of the figures");
  cmd->add_option("--seconds", args->options.seconds, "Time budget per measurement, s")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--world", args->options.world, "World name or file, where it applies");
  cmd->add_option("--set", args->sets, "Benchmark parameter key=value (repeatable)");
  cmd->callback([args] {
    for (const auto& kv : args->sets) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw CLI::ValidationError("--set", "expected key=value, got '" + kv + "'");
      }
      args->options.params[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    const bench::Benchmark* found = bench::Find(args->name);
    if (found == nullptr) {
      std::string known;
      for (const auto& b : bench::All()) known += (known.empty() ? "" : ", ") + b.name;
      throw CLI::ValidationError("name", "unknown benchmark '" + args->name +
                                             "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    bench::Report report(args->options.json);
    found->run(args->options, report);
    report.Finish();
  });
}

}  // namespace brhpo::app
