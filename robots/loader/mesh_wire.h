// The reply of the mesh import program (brhpo-mesh-import) to the loader, on its stdout: one
// byte (0: triangles follow, 1: an error message follows), then three uint64 counts (vertices,
// normals, indices) and the raw arrays, or the message's bytes. Both sides are this build's, so
// the format is the machine's own byte order.
#pragma once

#include <string>

#include "robots/loader/robot_model.h"

namespace brhpo {

std::string EncodeMeshReply(const TriangleMesh& mesh);
std::string EncodeMeshError(const std::string& message);

// Throws brhpo::Error(reason) for an error reply, or a reply that is empty or malformed.
TriangleMesh DecodeMeshReply(const std::string& reply);

}  // namespace brhpo
