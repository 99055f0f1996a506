// `brhpo robot info FILE`: load any URDF (a file, or a shipped model by name) and print what the
// loader made of it (robots/loader/robot_report.h), or its one error message (exit 1).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "robots/loader/robot_report.h"
#include "robots/loader/shipped_robots.h"
#include "robots/loader/urdf_loader.h"

namespace brhpo::app {
namespace {

struct RobotInfoArgs {
  std::string file;
  bool json = false;
  bool strict = false;
  std::string base = "auto";
  std::vector<std::string> package_path;
};

}  // namespace

void RegisterRobotCommands(CLI::App& app) {
  CLI::App* robot = app.add_subcommand("robot", "Inspect robot descriptions (URDF)");
  robot->require_subcommand(1);

  auto args = std::make_shared<RobotInfoArgs>();
  CLI::App* info = robot->add_subcommand(
      "info", "Load a URDF and print its links, joints, actuators, masses and simulatability");
  info->add_option("file", args->file, "URDF file, or a shipped robot name (ant, arm, ...)")
      ->required();
  info->add_flag("--json", args->json, "print one JSON object instead of text");
  info->add_flag("--strict", args->strict,
                 "every repair, leniency and unsupported element is an error, not a warning");
  info->add_option("--package-path", args->package_path,
                   "folder searched for package://NAME/ (a package folder or one holding "
                   "packages); repeatable, searched before ROS_PACKAGE_PATH");
  info->add_option("--base", args->base,
                   "auto: fixed when the root link is 'world' or has mass 0 (as PyBullet), "
                   "else floating")
      ->check(CLI::IsMember({"auto", "fixed", "floating"}));
  info->callback([args] {
    LoadOptions options;
    options.strict = args->strict;
    options.package_path = args->package_path;
    options.log_warnings = false;  // the report lists them
    options.base = args->base == "fixed"      ? LoadOptions::Base::kFixed
                   : args->base == "floating" ? LoadOptions::Base::kFloating
                                              : LoadOptions::Base::kAuto;
    const RobotModel model = LoadRobot(ResolveRobotPath(args->file), options);
    std::cout << (args->json ? RobotReportJson(model) : RobotReportText(model));
  });
}

}  // namespace brhpo::app
