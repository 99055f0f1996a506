// Subcommands of issue 3 (robots). Placeholder until that issue lands.
#include "app/commands.h"

namespace brhpo::app {

void RegisterRobotCommands(CLI::App& app) {}

}  // namespace brhpo::app
