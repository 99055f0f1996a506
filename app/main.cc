// brhpo: train, render and author hierarchical-RL tasks in Bullet. Wiring only.
#include <csignal>
#include <cstdio>
#include <exception>

#include "app/commands.h"
#include "common/error.h"

#ifndef BRHPO_VERSION
#define BRHPO_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  // A write past RLIMIT_FSIZE fails with EFBIG and is reported like a full disk (the file, the
  // reason, a non-zero exit, the last checkpoint intact) instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"brhpo: Bidirectional-Reachable Hierarchical Policy Optimization in Bullet"};
  app.set_version_flag("--version", std::string("brhpo ") + BRHPO_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  brhpo::app::RegisterTrainCommands(app);
  brhpo::app::RegisterWorldCommands(app);
  brhpo::app::RegisterRenderCommands(app);
  brhpo::app::RegisterPlotCommands(app);  // adds `world preview` to the group above
  brhpo::app::RegisterRobotCommands(app);
  brhpo::app::RegisterBenchCommand(app);
  brhpo::app::RegisterSweepCommands(app);
  brhpo::app::RegisterReportCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every argument error exits 2 with CLI11's message.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const brhpo::app::CommandExit& e) {
    return e.code;
  } catch (const brhpo::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
