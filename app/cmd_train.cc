// Subcommands of issue 6 (trainer). Placeholder until that issue lands.
#include "app/commands.h"

namespace brhpo::app {

void RegisterTrainCommands(CLI::App& app) {}

}  // namespace brhpo::app
