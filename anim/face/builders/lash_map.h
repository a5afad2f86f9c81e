#pragma once
// The ICT head's lash map: the kit's lash cards (three on each lid) carry strands painted in
// their UV tile at build time from looks/skin_maps.json's "lashes" (docs/LOOK.md, "Lashes"): an
// RGBA image whose alpha is each texel's coverage by the strands and whose colour is
// looks/materials.json's lash colour. The glTF reads it as the lashes' base colour texture with
// alphaMode MASK, so a card is solid only on its strands.
#include "anim/face/character.h"

#include <filesystem>
#include <vector>

namespace mien::anim {

struct LashMap {
  int width = 0, height = 0;  // one UDIM tile
  int tile = 0;               // its u offset: the cards' s lies in [tile, tile + 1)
  std::vector<float> rgba;    // per texel, rows from the top (t down), colour ACEScg linear
  float alpha_cutoff = 0.5f;  // the glTF material's alphaCutoff
  float alpha(int x, int y) const { return rgba[4 * (static_cast<std::size_t>(y) * width + x) + 3]; }
};

// Paints the strands over the cards of material `lashes` (each a UV island; its root is the end
// of its t range nearer the back of the head, the upper cards those above the eye's others).
// Throws InputError naming a malformed rules or materials file, or a character without cards.
LashMap paint_lash_map(const Character& c, const std::filesystem::path& rules, const std::filesystem::path& materials);

}  // namespace mien::anim
