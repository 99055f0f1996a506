// Triangle meshes from files (OBJ, STL, DAE and whatever else assimp reads), for URDF <mesh>.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "common/error.h"
#include "robots/loader/robot_model.h"

namespace brhpo {

// Loads every mesh of the file at `path` into one triangle mesh, node transforms and a DAE
// file's <unit> applied (its <up_axis> ignored: URDF takes mesh coordinates as they are, like
// RViz), then multiplied component-wise by `scale`. Vertices are
// indexed (identical vertices joined) and faces triangulated. Throws brhpo::Error at `where`
// (with the path in the message) if the file is missing, assimp cannot read it, or it holds no
// triangle. assimp runs in a process of its own (the program brhpo-mesh-import, started
// afresh, so that it is safe from any thread), so that a malformed file on which it crashes,
// hangs or allocates without bound is refused too; that process's limits are
// BRHPO_MESH_MEMORY_MB (default 4096 MiB resident) and BRHPO_MESH_SECONDS (default 120 s).
std::shared_ptr<const TriangleMesh> LoadTriangleMesh(const std::string& path,
                                                     const Eigen::Vector3d& scale,
                                                     const Location& where);

// The mesh import program: $BRHPO_MESH_IMPORTER when set (an Error if that is not an
// executable file), else brhpo-mesh-import beside the running program, else the one this build
// made. Throws brhpo::Error naming the places it looked when there is none.
std::string MeshImporterPath();

}  // namespace brhpo
