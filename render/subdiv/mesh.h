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
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<int> triangle_material;         // one index into material_names per triangle
  std::vector<std::string> material_names;    // e.g. skin, sclera, iris, pupil, teeth, mouth
  // The modelled polygons, when the mesh has more than triangles: polygon p of n sides is the
  // fan of n - 2 consecutive triangles (v0 v1 v2), (v0 v2 v3), ... in order. Empty: every
  // triangle is a face. Quads subdivide with Catmull-Clark (docs/render.md).
  std::vector<int> polygon_sizes;
  // Texture coordinates, face-varying (a seam gives a vertex one per side): corner k of
  // triangle t has uvs[triangle_uvs[t][k]]; s to the right, t down from the image's top-left
  // (glTF's TEXCOORD_0). Both empty: no texture coordinates.
  std::vector<Imath::V2f> uvs;
  std::vector<std::array<int, 3>> triangle_uvs;
};

// Throws std::invalid_argument when indices are out of range, sizes disagree, or a polygon's
// triangles (with their texture coordinates) are not its fan.
void validate(const MeshTopology& topology);

// The faces as polygons (from polygon_sizes, or the triangles themselves) and, for each, the
// index of its first triangle. Expects a validated topology.
struct PolygonList {
  std::vector<int> sizes;
  std::vector<int> vertices;        // all polygons' vertices, concatenated
  std::vector<int> first_triangle;  // per polygon
  std::vector<int> uvs;             // all polygons' corners' texture coordinates, as vertices
};
PolygonList polygons_of(const MeshTopology& topology);

// Control positions the renderer can trace: finite and within +-kMaxCoordinate on every axis.
// The camera is fitted to the subject's bounds, and Embree's rays are valid only within about
// +-1.8e18 (beyond, Embree stops on an assertion), so one far-out vertex must be refused first.
// 1e6 leaves room for any head in any unit while float precision still resolves a face.
inline constexpr float kMaxCoordinate = 1e6f;
// Throws std::invalid_argument naming the first vertex out of range.
void validate_positions(std::span<const Imath::V3f> positions);

// A refined (render) mesh for one frame: positions and shading normals (the limit surface's
// when it comes from Subdivider).
struct RefinedFrame {
  std::vector<Imath::V3f> positions;
  std::vector<Imath::V3f> normals;
};

// Area-weighted smooth vertex normals (unit length; zero-area fans give (0,0,1)).
void smooth_vertex_normals(const MeshTopology& topology, const std::vector<Imath::V3f>& positions,
                           std::vector<Imath::V3f>& normals);

}  // namespace mien::render
