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
    looks.set_maps(character.materials[i], texture_map(t.base_color), texture_map(t.metallic_roughness));
  }
  return looks;
}

}  // namespace mien::cli
