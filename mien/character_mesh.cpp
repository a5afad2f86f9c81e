#include "mien/character_mesh.h"

namespace mien::cli {

render::MeshTopology render_topology(const anim::Character& character) {
  render::MeshTopology topology;
  topology.vertex_count = static_cast<int>(character.positions.size());
  topology.triangles = character.triangles;
  topology.triangle_material = character.triangle_material;
  topology.material_names = character.materials;
  topology.polygon_sizes = character.polygon_sizes;
  return topology;
}

std::vector<Imath::V3f> eye_points(const anim::Character& character) {
  std::vector<Imath::V3f> eyes;
  for (const std::string side : {"l", "r"}) {
    Imath::V3f sum(0.0f);
    for (const std::string& name :
         {"eyelid_upper_" + side, "eyelid_lower_" + side, "eye_corner_" + side + "_in", "eye_corner_" + side + "_out"})
      sum += character.positions[character.keypoint(name)];
    eyes.push_back(sum / 4.0f);
  }
  return eyes;
}

}  // namespace mien::cli
