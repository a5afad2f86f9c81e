#pragma once
// A seamless backdrop (a cyclorama, the photographer's sweep): a floor that curves up into a
// wall behind the subject through a quarter-circle cove, so no corner shows. A real mesh in the
// traced scene with its own material: it takes the subject's shadows, lights the subject back
// by bounce, and what the camera sees of it is the frame's background layer, not the subject's
// beauty (frame_image.h). Described in the scene file ("backdrop", docs/render.md).
#include <Imath/ImathVec.h>

#include <array>
#include <string>
#include <vector>

#include "render/subdiv/mesh.h"

namespace mien::render {

struct Backdrop {
  // The floor's height, the wall's plane (it faces +z, towards the camera side) and the cove's
  // radius between them; the wall rises to top_y and the floor reaches forward to front_z; x
  // from center_x - width / 2 to center_x + width / 2. Scene units (subject units in a
  // "space": "subject" file, scaled with the subject).
  float floor_y = -1.0f;
  float wall_z = -2.0f;
  float radius = 0.5f;
  float top_y = 3.0f;
  float front_z = 3.0f;
  float center_x = 0.0f;
  float width = 8.0f;
  // Rows of quads around the cove: 24 keep the flat facets' normals within 2 degrees of the
  // circle's (the shading normals are the circle's exact ones).
  int cove_segments = 24;
  std::string material = "backdrop";  // a material of looks/materials.json
};

// The backdrop tessellated: a strip of quads along the profile (the floor, the cove's rows, the
// wall), each two triangles counter-clockwise seen from the front, with the profile's exact
// normals and texture coordinates s along x, t down the profile from the wall's top (its arc
// length over the whole).
struct BackdropMesh {
  std::vector<Imath::V3f> positions, normals;
  std::vector<Imath::V2f> uvs;  // one per position
  std::vector<std::array<int, 3>> triangles;
  std::string material;  // Backdrop::material
};
BackdropMesh backdrop_mesh(const Backdrop& backdrop);

}  // namespace mien::render

namespace mien::render {

// `subject` (a refined topology) with the backdrop's triangles after its own, all of one
// material appended to its names (backdrop.material), and its vertices after the subject's;
// texture coordinates appended where the subject has them.
MeshTopology with_backdrop(const MeshTopology& subject, const BackdropMesh& backdrop);

}  // namespace mien::render
