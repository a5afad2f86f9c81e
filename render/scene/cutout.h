#pragma once
// Alpha-tested cutouts (glTF alphaMode MASK, Material::opacity_map): the lash cards are solid
// only where their opacity map reads at least the material's cutoff, for camera rays, shadow
// rays and walks alike. The test reads the map's finest level at the hit's texture coordinates
// (bilinear, no footprint), so a strand is as thin far away as near: the pixel's samples, not
// the map's mip levels, average it into the pixel. A function of the hit alone: deterministic.
#include <span>

#include "render/scene/embree_scene.h"
#include "render/scene/material.h"
#include "render/scene/texture.h"
#include "render/subdiv/mesh.h"

namespace mien::render {

// Installs the test on `scene` for every triangle of `refined` whose material is a cutout
// (`materials` indexed by refined.triangle_material). Throws std::invalid_argument where such a
// material's map is not in `textures` or the mesh has no texture coordinates. `refined` and
// `textures` must outlive the scene's use of the test.
void install_cutouts(EmbreeScene& scene, const MeshTopology& refined, std::span<const Material> materials,
                     const TextureSet* textures);

}  // namespace mien::render
