// Built when BRHPO_WITH_RENDER is OFF: the render commands say why they are missing.
#include "app/commands.h"
#include "common/error.h"

namespace brhpo::app {

void RegisterRenderCommands(CLI::App& app) {
  for (const char* name : {"render", "plot"}) {
    auto* cmd = app.add_subcommand(name, "(unavailable: built with BRHPO_WITH_RENDER=OFF)");
    cmd->allow_extras();
    cmd->callback([] {
      throw brhpo::Error("this brhpo was built without rendering (BRHPO_WITH_RENDER=OFF)");
    });
  }
}

}  // namespace brhpo::app
