// A Scene of a world file alone, without physics and without the robot: for previews; and what
// top-down maps of a world add to a scene (the training-goal region, chasm pits, the legend).
#pragma once

#include <optional>

#include "render/camera.h"
#include "render/image.h"
#include "render/scene_renderer.h"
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

// ---- Top-down maps: what `brhpo world preview` and the `top` camera of `brhpo render` add.

// Adds to a maze's scene (the preview's or the simulator's) what a map shows that the world's
// geometry does not: the training-goal region shaded faintly (translucent blue, alpha 0.2, just
// above each cell's floor: every free cell for `free`, the box's part of every free cell for
// `box`, a disc of the success radius round each point for `list`) and a dark pit floor in
// every chasm cell. Arm worlds get nothing. Visuals are named "map_*".
void AddMapVisuals(const WorldSpec& spec, Scene* scene);

// Render options of a maze's top-down map: the floor only under the grid (the outside shows the
// background) with its grid lines on the cell boundaries. Arm worlds: unchanged.
void ApplyMapStyle(const WorldSpec& spec, RenderOptions* options);

struct PreviewOptions {
  int width = 0;   // px; 0 = 800 wide, the height from the grid's aspect (top camera) or 4:3
  int height = 0;  // px; 0 = from width
  std::optional<CameraKind> camera;  // default: top for mazes, fixed for arm worlds
  bool grid_labels = false;          // the x of each column and the y of each row on the edges
  int supersample = 2;
  int msaa_samples = 4;  // one picture: the finest anti-aliasing
};

// The picture of `brhpo world preview`: WorldPreviewScene with the map visuals, seen from above
// by default (arm worlds: the fixed camera), with a caption (name, grid size, cell size; what the
// shading and numbers mean). Seen from above it carries the map legend, as the top camera of
// `brhpo render` does: a maze's axes at the start, scale bar, outlines and goal numbers; an arm
// world's axes at the robot's base and the scale bar. Throws brhpo::Error when OSMesa is missing
// or a size is out of range.
Image RenderWorldPreview(const WorldSpec& spec, const PreviewOptions& options = {});

}  // namespace brhpo::render
