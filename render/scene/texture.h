#pragma once
// Material maps over a surface's texture coordinates, held resident: every MIP level that
// OpenImageIO's TextureSystem serves for a map's file (its own levels; an untiled one, a user's
// PNG, mipmapped by the system's automip), read once through it and filtered as
// OpenImageIO's TextureSystem filters an isotropic footprint (bilinear within a level and between
// the two levels around the footprint), periodic wrap. Colour maps are converted from their
// file's colour space (OpenImageIO's oiio:ColorSpace: "sRGB" for PNG and JPEG, "Linear" for EXR,
// both names in looks/config.ocio) to the working space ACEScg through OCIO, after filtering;
// data maps (roughness) are not.
#include <Imath/ImathVec.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "render/color/color.h"

namespace mien::render {

// A map's file and where the surface's (s, t) land in it: glTF's KHR_texture_transform,
// (s, t)' = offset + R(rotation) (scale * (s, t)), t down from the image's top.
struct TextureMap {
  std::filesystem::path file;  // empty: no map
  Imath::V2f offset{0.0f}, scale{1.0f};
  float rotation = 0.0f;  // radians
  // The value read: a colour (RGB, converted to ACEScg), three data channels as they are (a
  // glTF normal map's tangent-space vector) or one data channel (the green of a glTF
  // metallic-roughness map for roughness, its blue for metallic; the red of a glTF occlusion
  // map; the alpha of a glTF base colour map for a cutout, 1 where the file has no fourth
  // channel).
  enum class Kind { color, green, alpha, blue, red, vector } kind = Kind::color;
  bool empty() const { return file.empty(); }
  // Where the surface's (s, t) land in the image, by the transform above (in [0, 1] per turn
  // of the periodic wrap).
  Imath::V2f image_coordinates(const Imath::V2f& st) const;
};

class TextureSet {
 public:
  // Opens every map (none may be empty). Throws std::runtime_error naming a file that cannot
  // be read or a colour space looks/config.ocio does not know.
  TextureSet(const std::vector<TextureMap>& maps, const ColorConfig& colors);
  ~TextureSet();
  TextureSet(const TextureSet&) = delete;
  TextureSet& operator=(const TextureSet&) = delete;

  std::size_t size() const { return maps_.size(); }
  // Map i at the surface's (s, t), filtered over a square footprint `width` wide in (s, t)
  // (before the map's transform; a non-uniform scale filters over its narrower side): RGB in
  // ACEScg for a colour map, the file's RGB for a vector map, (g, g, g) or (a, a, a) for a
  // one-channel data map. Width 0 reads the finest level (bilinear). An alpha map is always read
  // at its finest level, bilinear, as an alpha test wants (cutout.h).
  // Thread-safe and deterministic.
  Imath::V3f lookup(std::size_t i, const Imath::V2f& st, float width) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<TextureMap> maps_;
};

}  // namespace mien::render
