// Subcommands of issue 7 (renderer). Placeholder until that issue lands.
#include "app/commands.h"

namespace brhpo::app {

void RegisterRenderCommands(CLI::App& app) {}

}  // namespace brhpo::app
