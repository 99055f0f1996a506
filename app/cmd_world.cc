// Subcommands of issue 4 (worlds). Placeholder until that issue lands.
#include "app/commands.h"

namespace brhpo::app {

void RegisterWorldCommands(CLI::App& app) {}

}  // namespace brhpo::app
