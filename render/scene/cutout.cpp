#include "render/scene/cutout.h"

#include <stdexcept>

namespace mien::render {

void install_cutouts(EmbreeScene& scene, const MeshTopology& refined, std::span<const Material> materials,
                     const TextureSet* textures) {
  std::vector<unsigned char> cutout(refined.triangles.size(), 0);
  bool any = false;
  for (std::size_t t = 0; t < cutout.size(); ++t) {
    const Material& m = materials[static_cast<std::size_t>(refined.triangle_material[t])];
    if (!m.is_cutout()) continue;
    if (!textures || static_cast<std::size_t>(m.opacity_map) >= textures->size() ||
        refined.triangle_uvs.size() != refined.triangles.size())
      throw std::invalid_argument("cutout material '" + m.name + "' has no opacity map or the mesh no texture coordinates");
    cutout[t] = 1;
    any = true;
  }
  if (!any) return scene.set_cutout(std::move(cutout), {});
  scene.set_cutout(std::move(cutout), [&refined, materials, textures](unsigned t, float u, float v) {
    const Material& m = materials[static_cast<std::size_t>(refined.triangle_material[t])];
    const auto& uv = refined.triangle_uvs[t];
    const Imath::V2f st = refined.uvs[uv[0]] * (1.0f - u - v) + refined.uvs[uv[1]] * u + refined.uvs[uv[2]] * v;
    return textures->lookup(static_cast<std::size_t>(m.opacity_map), st, 0.0f).x >= m.alpha_cutoff;
  });
}

}  // namespace mien::render
