#pragma once
// The ICT head's skin albedo and roughness maps, painted in its UV space at build time from
// looks/skin_maps.json (schema in docs/LOOK.md, "Skin maps") and looks/materials.json's skin and
// lips: lips redder and glossier with a soft border, cheeks warmer, the T-zone shinier.
#include "anim/face/builders/landmark_rig.h"
#include "anim/face/character.h"

#include <filesystem>
#include <vector>

namespace mien::anim {

struct SkinMaps {
  int width = 0, height = 0;      // the image covers `tiles` UDIM tiles side by side
  int tiles = 1;
  std::vector<float> albedo;      // RGB per texel, ACEScg linear, rows from the top (t down)
  std::vector<float> roughness;   // one per texel, GGX roughness
  // The (s, t) transform a glTF texture needs to read these tiles as one image.
  Imath::V2f scale() const { return {1.0f / static_cast<float>(tiles), 1.0f}; }
};

// Paints the maps over the triangles of the `skin` and `lips` materials of c (texture
// coordinates required). Texels no triangle covers take the nearest painted value within a few
// texels (so filtering at an island's border reads skin), and the skin's constants beyond.
// Throws InputError naming a file that is malformed.
SkinMaps paint_skin_maps(const Character& c, const Landmarks68& landmarks, const std::filesystem::path& rules,
                         const std::filesystem::path& materials);
std::filesystem::path default_skin_map_rules();

}  // namespace mien::anim
