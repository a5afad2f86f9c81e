#include "mien/character_mesh.h"

namespace mien::cli {

render::MeshTopology render_topology(const anim::Character& character) {
  render::MeshTopology topology;
  topology.vertex_count = static_cast<int>(character.positions.size());
  topology.triangles = character.triangles;
  topology.triangle_material = character.triangle_material;
  topology.material_names = character.materials;
  topology.polygon_sizes = character.polygon_sizes;
  topology.uvs = character.uvs;
  topology.triangle_uvs = character.triangle_uvs;
  return topology;
}

namespace {
render::TextureMap texture_map(const anim::TextureRef& ref) {
  render::TextureMap map;
  map.file = ref.file;
  map.offset = ref.offset;
  map.scale = ref.scale;
  map.rotation = ref.rotation;
  return map;
}
}  // namespace

render::MaterialLibrary character_looks(const anim::Character& character, render::MaterialLibrary looks) {
  if (character.triangle_uvs.empty()) return looks;
  for (std::size_t i = 0; i < character.material_textures.size(); ++i) {
    const anim::MaterialTextures& t = character.material_textures[i];
    // A cutout reads its opacity from the base colour map's alpha (glTF alphaMode MASK).
    const render::TextureMap opacity = t.alpha_cutoff > 0.0f ? texture_map(t.base_color) : render::TextureMap{};
    looks.set_maps(character.materials[i], texture_map(t.base_color), texture_map(t.metallic_roughness), opacity,
                   t.alpha_cutoff);
  }
  return looks;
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
