// The `brhpo` command line: each module's subcommands are registered by one function here.
//
// Subcommand callbacks report failure by throwing brhpo::Error (printed as one line, exit 1)
// or CommandExit (a specific exit code after the command printed its own output). Argument
// errors are CLI11's and exit with code 2.
#pragma once

#include <CLI/CLI.hpp>

namespace brhpo::app {

// Thrown by a subcommand to end the program with this exit code (its output already printed).
struct CommandExit {
  int code = 1;
};

void RegisterRobotCommands(CLI::App& app);   // robot info            (cmd_robot.cc)
void RegisterWorldCommands(CLI::App& app);   // world check, list     (cmd_world.cc)
void RegisterTrainCommands(CLI::App& app);   // train, eval           (cmd_train.cc)
void RegisterRenderCommands(CLI::App& app);  // render RUN            (cmd_render.cc)
void RegisterPlotCommands(CLI::App& app);    // plot, world preview   (cmd_plot.cc)
void RegisterBenchCommand(CLI::App& app);    // bench NAME            (cmd_bench.cc)
void RegisterSweepCommands(CLI::App& app);   // sweep plan|run|slurm|status (cmd_sweep.cc)
void RegisterReportCommand(CLI::App& app);   // report RUNS...        (cmd_report.cc)

// The `world` group (cmd_world.cc): found when a module registered it already, else created.
// Both cmd_world.cc and cmd_plot.cc add their subcommands to it, in either order. (Without
// rendering, cmd_render_disabled.cc registers render, plot and world preview, saying why they
// cannot run.)
CLI::App* WorldGroup(CLI::App& app);

}  // namespace brhpo::app
