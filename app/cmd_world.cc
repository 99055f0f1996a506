// `brhpo world`: check, list and show world files. The renderer adds `world preview` to the
// same group (WorldGroup, app/commands.h).
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "worlds/loader/world_loader.h"
#include "worlds/loader/world_report.h"

namespace brhpo::app {

CLI::App* WorldGroup(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == "world") return sub;
  }
  CLI::App* world = app.add_subcommand("world", "Check, list, show and preview world files");
  world->require_subcommand(1);
  return world;
}

void RegisterWorldCommands(CLI::App& app) {
  CLI::App* world = WorldGroup(app);

  // world check FILE...: the errors, or one summary line per file; exit 1 on any error.
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* check =
      world->add_subcommand("check", "Load and validate world files (or shipped names)");
  check->add_option("files", *files, "world files (*.yaml) or shipped world names")->required();
  check->callback([files] {
    if (CheckWorlds(*files, std::cout, std::cerr) > 0) throw CommandExit{1};
  });

  // world list: the shipped worlds, one line each.
  CLI::App* list = world->add_subcommand("list", "List the shipped worlds");
  list->callback([] {
    std::cout << "shipped worlds in " << WorldsDir() << ":\n";
    if (ListWorlds(std::cout) > 0) throw CommandExit{1};
  });

  // world show FILE: a text preview of the grid, goals and blocks.
  auto shown = std::make_shared<std::string>();
  CLI::App* show = world->add_subcommand("show", "Print a text preview of a world");
  show->add_option("file", *shown, "world file (*.yaml) or shipped world name")->required();
  show->callback([shown] { std::cout << TextPreview(LoadWorldByNameOrPath(*shown)); });
}

}  // namespace brhpo::app
