// The `brhpo` command line as a user meets it: help, version, argument errors and exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "tests/support/run_captured.h"

namespace {

using brhpo::testing::CliRun;

CliRun Brhpo(const std::string& args) {
  return brhpo::testing::RunCaptured(std::string(BRHPO_BINARY) + " " + args);
}

TEST(CliTest, HelpListsTheSubcommands) {
  const CliRun run = Brhpo("--help");
  EXPECT_EQ(run.code, 0);
  for (const char* sub : {"train", "eval", "render", "plot", "world", "robot", "bench"}) {
    EXPECT_NE(run.output.find(std::string("  ") + sub + " "), std::string::npos)
        << "missing subcommand " << sub << " in:\n"
        << run.output;
  }
}

TEST(CliTest, VersionPrintsTheProjectVersion) {
  const CliRun run = Brhpo("--version");
  EXPECT_EQ(run.code, 0);
  EXPECT_EQ(run.output, std::string("brhpo ") + BRHPO_VERSION + "\n");
}

TEST(CliTest, ArgumentErrorsExitWithCode2) {
  EXPECT_EQ(Brhpo("").code, 2);
  const CliRun unknown = Brhpo("no-such-command");
  EXPECT_EQ(unknown.code, 2);
  const CliRun bench = Brhpo("bench no-such-benchmark");
  EXPECT_EQ(bench.code, 2);
  EXPECT_NE(bench.output.find("unknown benchmark 'no-such-benchmark'"), std::string::npos)
      << bench.output;
  EXPECT_EQ(Brhpo("bench --seconds -1 physics").code, 2);
}

TEST(CliTest, EverySubcommandHasHelp) {
  for (const char* sub : {"train", "eval", "render", "plot", "world", "robot", "bench"}) {
    const CliRun run = Brhpo(std::string(sub) + " --help");
    EXPECT_EQ(run.code, 0) << sub << ":\n" << run.output;
    EXPECT_NE(run.output.find(std::string("brhpo ") + sub), std::string::npos)
        << "no usage line for " << sub << ":\n"
        << run.output;
  }
}

}  // namespace
