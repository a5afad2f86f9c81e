#pragma once
// The mesh interface between the animation side and the renderer. The topology is fixed for a
// character; per frame only the control positions (one Imath::V3f per vertex) change.
#include <Imath/ImathVec.h>

#include <array>
#include <span>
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

// Control positions the renderer can trace: finite and within +-kMaxCoordinate on every axis.
// The camera is fitted to the subject's bounds, and Embree's rays are valid only within about
// +-1.8e18 (beyond, Embree stops on an assertion), so one far-out vertex must be refused first.
// 1e6 leaves room for any head in any unit while float precision still resolves a face.
inline constexpr float kMaxCoordinate = 1e6f;
// Throws std::invalid_argument naming the first vertex out of range.
void validate_positions(std::span<const Imath::V3f> positions);

// A refined (render) mesh for one frame: positions and smooth vertex normals.
struct RefinedFrame {
  std::vector<Imath::V3f> positions;
  std::vector<Imath::V3f> normals;
};

// Area-weighted smooth vertex normals (unit length; zero-area fans give (0,0,1)).
void smooth_vertex_normals(const MeshTopology& topology, const std::vector<Imath::V3f>& positions,
                           std::vector<Imath::V3f>& normals);

}  // namespace mien::render
