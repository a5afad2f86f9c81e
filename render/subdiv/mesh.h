#pragma once
// The mesh interface between the animation side and the renderer. The topology is fixed for a
// character; per frame only the control positions (one Imath::V3f per vertex) change.
#include <Imath/ImathVec.h>

#include <array>
#include <string>
#include <vector>

namespace mien::render {

struct MeshTopology {
  int vertex_count = 0;
  std::vector<std::array<int, 3>> triangles;  // all faces are triangles
  std::vector<int> triangle_material;         // one index into material_names per triangle
  std::vector<std::string> material_names;    // e.g. skin, sclera, iris, pupil, teeth, mouth
};

// Throws std::invalid_argument when indices are out of range or sizes disagree.
void validate(const MeshTopology& topology);

// A refined (render) mesh for one frame: positions and smooth vertex normals.
struct RefinedFrame {
  std::vector<Imath::V3f> positions;
  std::vector<Imath::V3f> normals;
};

// Area-weighted smooth vertex normals (unit length; zero-area fans give (0,0,1)).
void smooth_vertex_normals(const MeshTopology& topology, const std::vector<Imath::V3f>& positions,
                           std::vector<Imath::V3f>& normals);

}  // namespace mien::render
