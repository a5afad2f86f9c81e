#pragma once
// Tangent frames for tangent-space normal maps (glTF's normalTexture), generated from a mesh's
// texture coordinates as MikkTSpace generates them (the convention glTF and Blender's exporter
// use when a mesh has no TANGENT): each triangle's tangent dP/ds and bitangent -dP/dt (towards
// the image's top; t runs down), projected into each corner's tangent plane, normalised and
// weighted by the corner's angle, summed per texture coordinate. A UV seam or a mirrored island
// has its own texture coordinates on each side, so its frames are not averaged across it.
#include <Imath/ImathVec.h>

#include <span>
#include <vector>

#include "render/subdiv/mesh.h"

namespace mien::render {

// Per texture coordinate (topology.uvs), from the frame's positions and smooth vertex normals:
// xyz the unit tangent, perpendicular to its vertex's normal; w the handedness, +1 or -1: the
// bitangent is w cross(normal, tangent). A coordinate no triangle with a usable (s, t) mapping
// uses gets a tangent perpendicular to its normal and w = 1. A coordinate is taken to belong
// to one vertex (glTF's, one per vertex, and OpenSubdiv's face-varying refinement's).
std::vector<Imath::V4f> vertex_tangents(const MeshTopology& topology, std::span<const Imath::V3f> positions,
                                        std::span<const Imath::V3f> normals);

}  // namespace mien::render
