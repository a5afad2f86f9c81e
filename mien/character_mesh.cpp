#include "mien/character_mesh.h"

#include "render/color/color.h"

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
// glTF's colours (baseColorFactor) are linear with sRGB's primaries: looks/config.ocio's name.
constexpr const char* kGltfLinearSpace = "Linear sRGB";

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
  // The glTF's own metallic-roughness for each material the look does not name: its base colour
  // factor from linear sRGB (glTF's) to ACEScg, its metallic and roughness factors, the
  // dielectric's F0 0.04 (glTF's index 1.5); its textures multiply them (below).
  std::vector<bool> own(character.materials.size(), false);
  const render::ColorConfig colors(render::ColorConfig::default_path());
  for (std::size_t i = 0; i < character.materials.size(); ++i) {
    if (looks.contains(character.materials[i])) continue;
    const anim::MaterialFactors f = i < character.material_factors.size() ? character.material_factors[i] : anim::MaterialFactors{};
    render::Material m;
    m.name = character.materials[i];
    float rgb[3] = {f.base_color.x, f.base_color.y, f.base_color.z};
    colors.to_working_processor(kGltfLinearSpace).apply(rgb, 1);
    m.base_color = Imath::V3f(rgb[0], rgb[1], rgb[2]);
    float emissive[3] = {f.emissive.x, f.emissive.y, f.emissive.z};
    colors.to_working_processor(kGltfLinearSpace).apply(emissive, 1);
    m.emission = Imath::V3f(emissive[0], emissive[1], emissive[2]);
    m.metallic = f.metallic;
    m.roughness = f.roughness;
    m.specular_f0 = 0.04f;
    m.maps_scale_constants = true;
    looks.add(m);
    own[i] = true;
  }
  if (character.triangle_uvs.empty()) return looks;
  for (std::size_t i = 0; i < character.material_textures.size(); ++i) {
    const anim::MaterialTextures& t = character.material_textures[i];
    // A cutout reads its opacity from the base colour map's alpha (glTF alphaMode MASK).
    const render::TextureMap opacity = t.alpha_cutoff > 0.0f ? texture_map(t.base_color) : render::TextureMap{};
    // The look's own materials keep their metalness (none is a metal); a user's read it from blue.
    const render::TextureMap metallic = own[i] ? texture_map(t.metallic_roughness) : render::TextureMap{};
    looks.set_maps(character.materials[i], texture_map(t.base_color), texture_map(t.metallic_roughness), opacity,
                   t.alpha_cutoff, metallic);
    // The surface detail for every material (a look's have no emission, so its emission map
    // times zero adds nothing there).
    looks.set_detail_maps(character.materials[i], {texture_map(t.normal), t.normal_scale, texture_map(t.occlusion),
                                                   t.occlusion_strength, texture_map(t.emissive)});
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
