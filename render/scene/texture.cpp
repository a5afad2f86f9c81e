#include "render/scene/texture.h"

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

namespace mien::render {

namespace {

// A map's texels, resident: the channels its kind reads, at every MIP level that OpenImageIO's
// TextureSystem serves for the file (a tiled, mipmapped file's own levels; an untiled one, a
// user's PNG, mipmapped by the system's automip), or at its finest alone. The system reads,
// converts and mipmaps; the lookups are ours, since its per-lookup cost through its tile cache
// was about 40 % of a preview frame's tracing (docs/BENCHMARKS.md, "Resident maps"). The skin's
// maps are 2048x1024 floats, about 43 MB with their levels, so holding them costs little.
class MipRaster {
 public:
  MipRaster(OIIO::TextureSystem& system, const std::string& file, int first_channel, int channels, bool finest_only)
      : channels_(channels) {
    const OIIO::ustring name(file);
    OIIO::TextureOpt whole;  // get_texels reads texels as they are: no filter, no wrap
    OIIO::ImageSpec spec;
    for (int m = 0; (m == 0 || !finest_only) && system.imagecache()->get_imagespec(name, spec, 0, m); ++m) {
      Level level{spec.width, spec.height, std::vector<float>(static_cast<std::size_t>(spec.width) * spec.height * channels)};
      if (!system.get_texels(name, whole, m, 0, spec.width, 0, spec.height, 0, 1, first_channel, first_channel + channels,
                             OIIO::TypeFloat, level.texels.data()))
        throw std::runtime_error("texture " + file + ": cannot be read (" + system.geterror() + ")");
      levels_.push_back(std::move(level));
    }
    if (levels_.empty()) throw std::runtime_error("texture " + file + ": cannot be read (" + system.geterror() + ")");
  }

  int channels() const { return channels_; }

  // The map at (u, v) in the image (periodic), filtered over `width` (a fraction of the image's
  // smaller side) as OpenImageIO's TextureSystem filters an isotropic footprint: the two levels
  // where the footprint spans one texel and half a texel of the smaller side, blended by
  // 2 w - 1 (w the texels it spans at the coarser), bilinear within each; the finest level
  // alone where the footprint is narrower than its texel, the coarsest where it is wider than
  // the whole map. Writes channels() floats.
  void lookup(const Imath::V2f& uv, float width, float* out) const {
    std::fill(out, out + channels_, 0.0f);
    const std::size_t n = levels_.size();
    std::size_t m = 0;
    while (m < n && width * static_cast<float>(std::min(levels_[m].width, levels_[m].height)) > 1.0f) ++m;
    if (m == n) return bilinear(levels_[n - 1], uv, 1.0f, out);
    if (m == 0) return bilinear(levels_[0], uv, 1.0f, out);
    const float spans = width * static_cast<float>(std::min(levels_[m].width, levels_[m].height));
    const float blend = std::clamp(2.0f * spans - 1.0f, 0.0f, 1.0f);
    if (blend < 1.0f) bilinear(levels_[m - 1], uv, 1.0f - blend, out);
    if (blend > 0.0f) bilinear(levels_[m], uv, blend, out);
  }

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<float> texels;  // row-major, top row first, channels_ floats a texel
  };

  // Adds `weight` times the bilinear interpolation between the four texel centres around (u, v),
  // wrapped periodically.
  void bilinear(const Level& level, const Imath::V2f& uv, float weight, float* out) const {
    const float x = uv.x * static_cast<float>(level.width) - 0.5f, y = uv.y * static_cast<float>(level.height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float ax = x - fx, ay = y - fy;
    const auto wrap = [](float i, int size) {
      const int m = static_cast<int>(i) % size;
      return m < 0 ? m + size : m;
    };
    const int x0 = wrap(fx, level.width), x1 = x0 + 1 == level.width ? 0 : x0 + 1;
    const int y0 = wrap(fy, level.height), y1 = y0 + 1 == level.height ? 0 : y0 + 1;
    const auto texel = [&](int px, int py, int c) {
      return level.texels[(static_cast<std::size_t>(py) * level.width + px) * channels_ + c];
    };
    for (int c = 0; c < channels_; ++c)
      out[c] += weight * ((1.0f - ay) * ((1.0f - ax) * texel(x0, y0, c) + ax * texel(x1, y0, c)) +
                          ay * ((1.0f - ax) * texel(x0, y1, c) + ax * texel(x1, y1, c)));
  }

  int channels_;
  std::vector<Level> levels_;
};

}  // namespace

struct TextureSet::Impl {
  std::vector<std::shared_ptr<const MipRaster>> rasters;  // null: an alpha map of a file without alpha (opaque)
  std::vector<std::optional<DisplayProcessor>> to_working;  // colour maps not already in the working space
};

Imath::V2f TextureMap::image_coordinates(const Imath::V2f& st) const {
  const float c = std::cos(rotation), s = std::sin(rotation);
  const Imath::V2f scaled(st.x * scale.x, st.y * scale.y);
  // KHR_texture_transform's rotation: counter-clockwise in the image (t down).
  return {offset.x + c * scaled.x + s * scaled.y, offset.y - s * scaled.x + c * scaled.y};
}

TextureSet::~TextureSet() = default;

TextureSet::TextureSet(const std::vector<TextureMap>& maps, const ColorConfig& colors)
    : impl_(std::make_unique<Impl>()), maps_(maps) {
  // A system of our own (not the process-wide shared one), so its settings are ours alone; only
  // for reading: the texels are copied out (MipRaster) and it goes when they are.
  const std::unique_ptr<OIIO::TextureSystem, void (*)(OIIO::TextureSystem*)> system(
      OIIO::TextureSystem::create(false), [](OIIO::TextureSystem* ts) { OIIO::TextureSystem::destroy(ts); });
  system->attribute("automip", 1);
  // (file, first channel, channels, finest level only) -> its texels
  std::map<std::tuple<std::string, int, int, bool>, std::shared_ptr<const MipRaster>> read;
  for (const TextureMap& map : maps_) {
    const std::string name = map.file.string();
    if (map.empty()) throw std::invalid_argument("TextureSet: a map without a file");
    OIIO::ImageSpec spec;
    if (!system->imagecache()->get_imagespec(OIIO::ustring(name), spec))
      throw std::runtime_error("texture " + name + ": cannot be read (" + system->geterror() + ")");
    const int channels = spec.nchannels;
    if (channels < (map.kind == TextureMap::Kind::green ? 2 : 1))
      throw std::runtime_error("texture " + name + ": has no green channel for roughness");
    if (map.kind == TextureMap::Kind::blue && channels < 3)
      throw std::runtime_error("texture " + name + ": has no blue channel for metallic");
    if (map.kind == TextureMap::Kind::vector && channels < 3)
      throw std::runtime_error("texture " + name + ": has fewer than three channels for a normal map");
    const bool colour = map.kind == TextureMap::Kind::color;
    if (colour) {
      const std::string space = spec.get_string_attribute("oiio:ColorSpace");
      // A file that names no colour space is taken as the working space (scene-linear).
      DisplayProcessor to = colors.to_working_processor(space.empty() ? colors.working_space() : space);
      impl_->to_working.emplace_back(to.identity() ? std::nullopt : std::optional(to));
    } else {
      impl_->to_working.emplace_back(std::nullopt);
    }
    // The channels read: a colour map's RGB (its one channel when grey), a vector map's RGB, one
    // channel of a data map; an alpha map at its finest level only (cutout.h). Maps that read the
    // same channels of one file (the skin and the lips share the skin's) share the texels.
    int first = 0, count = 1;
    const bool finest_only = map.kind == TextureMap::Kind::alpha;
    switch (map.kind) {
      case TextureMap::Kind::alpha: first = 3; break;
      case TextureMap::Kind::color: count = channels < 3 ? 1 : 3; break;  // a grey one, with or without alpha, as grey
      case TextureMap::Kind::vector: count = 3; break;
      case TextureMap::Kind::green: first = 1; break;
      case TextureMap::Kind::blue: first = 2; break;
      case TextureMap::Kind::red: break;
    }
    // glTF: a base colour map without alpha is opaque.
    if (finest_only && channels < 4) {
      impl_->rasters.emplace_back(nullptr);
      continue;
    }
    auto& shared = read[{name, first, count, finest_only}];
    if (!shared) shared = std::make_shared<const MipRaster>(*system, name, first, count, finest_only);
    impl_->rasters.push_back(shared);
  }
}

Imath::V3f TextureSet::lookup(std::size_t i, const Imath::V2f& st, float width) const {
  const TextureMap& map = maps_[i];
  const MipRaster* raster = impl_->rasters[i].get();
  if (!raster) return Imath::V3f(1.0f);
  // The footprint's narrower side in the image, as the TextureSystem's minor axis.
  const float footprint = width * std::min(std::abs(map.scale.x), std::abs(map.scale.y));
  float rgb[3] = {0.0f, 0.0f, 0.0f};
  raster->lookup(map.image_coordinates(st), footprint, rgb);
  if (raster->channels() == 1) rgb[1] = rgb[2] = rgb[0];
  if (const auto& to = impl_->to_working[i]) to->apply(rgb, 1);
  return {rgb[0], rgb[1], rgb[2]};
}

}  // namespace mien::render
