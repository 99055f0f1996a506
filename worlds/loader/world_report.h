// Text reports on worlds for the `brhpo world` commands (app/cmd_world.cc wires them).
//
// Kept here, next to the loader, so they are tested without the full executable.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "worlds/loader/world_spec.h"

namespace brhpo {

// One line describing a loaded world, e.g.
//   "AntMaze: maze 5x5 cells of 8 m, robot ant.urdf, goal_dim 2, 1 eval goal, 500 steps,
//    path to eval goals 48 m"
std::string WorldSummary(const WorldSpec& spec);

// `brhpo world check`: loads each file (or shipped name) and runs CheckWorldFiles. For a good
// world prints "FILE: ok: SUMMARY" to `out`; for a bad one prints each error (one line each,
// file:line:column: error: field: message) to `err`. Returns the number of worlds with errors.
int CheckWorlds(const std::vector<std::string>& files_or_names, std::ostream& out,
                std::ostream& err);

// `brhpo world list`: one line per shipped world, "NAME  KIND  DESCRIPTION", sorted by name.
// A shipped world that fails to load is listed with its error instead. Returns the number of
// such failures.
int ListWorlds(std::ostream& out);

// `brhpo world show`: a text preview. Mazes: the grid with x (columns) and y (rows) of the
// cell centres, then start, goal cells, blocks, evaluation and training goals, and the boxes.
// Arm worlds: robot, table, puck and goals.
std::string TextPreview(const WorldSpec& spec);

}  // namespace brhpo
