// A Scene of a world file alone, without physics and without the robot: for previews.
#pragma once

#include "sim/scene.h"
#include "worlds/loader/world_spec.h"

namespace brhpo::render {

// Mazes: every wall and platform box (worlds/loader/world_geometry.h StaticBoxes), the blocks
// where they stand at reset, a flat yellow disc on the start cell, a flat green disc on every
// evaluation goal and the goal marker on the first; bounds are the grid, floor z = 0.
// Arm worlds: the table and the puck at their reset place, a grey disc at the robot's base, the
// first evaluation goal; bounds are 1.2 m around the base. Colours match the simulator's
// (sim/tasks). Never throws for a WorldSpec the loader accepted.
Scene WorldPreviewScene(const WorldSpec& spec);

}  // namespace brhpo::render
