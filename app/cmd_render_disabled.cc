// Built when BRHPO_WITH_RENDER is OFF: the render commands exist and say why they cannot run.
#include "app/commands.h"
#include "common/error.h"

namespace brhpo::app {
namespace {

void Unavailable(CLI::App* cmd) {
  cmd->allow_extras();
  cmd->callback(
      [] { throw brhpo::Error("this brhpo was built without rendering (BRHPO_WITH_RENDER=OFF)"); });
}

const char* const kWhy = "(unavailable: built with BRHPO_WITH_RENDER=OFF)";

}  // namespace

void RegisterRenderCommands(CLI::App& app) { Unavailable(app.add_subcommand("render", kWhy)); }

void RegisterPlotCommands(CLI::App& app) {
  Unavailable(app.add_subcommand("plot", kWhy));
  // `world preview` joins the `world` group.
  Unavailable(WorldGroup(app)->add_subcommand("preview", kWhy));
}

}  // namespace brhpo::app
