#include "sim/tasks/make_env.h"

#include <utility>

#include "robots/loader/urdf_loader.h"
#include "sim/tasks/arm_env.h"
#include "sim/tasks/maze_env.h"
#include "sim/tasks/task_world.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {

EnvOptions NoiseOptions(double sigma) {
  EnvOptions options;
  if (sigma >= 0.0) options.noise_sigma = sigma;
  return options;
}

std::unique_ptr<TaskEnv> MakeEnv(const WorldSpec& spec, const EnvOptions& options) {
  // Missing robot files are reported with the world file's location, before the URDF loader.
  const std::vector<Error> problems = CheckWorldFiles(spec);
  if (!problems.empty()) throw problems.front();
  LoadOptions load;
  load.log_warnings = false;
  RobotModel robot = LoadRobot(spec.robot.urdf, load);
  tasks::ApplyEffortOverrides(spec, &robot);
  if (spec.kind == WorldKind::kMaze) {
    return std::make_unique<tasks::MazeEnv>(spec, std::move(robot), options);
  }
  return std::make_unique<tasks::ArmEnv>(spec, std::move(robot), options);
}

std::unique_ptr<TaskEnv> MakeEnv(const std::string& name_or_file, const EnvOptions& options) {
  return MakeEnv(LoadWorldByNameOrPath(name_or_file), options);
}

}  // namespace brhpo
