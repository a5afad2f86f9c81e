#include "render/scene/texture.h"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace mien::render {

namespace {
using OIIO::TextureSystem;
using OIIO::ustring;

// Tiles the system may hold at once: a 2k map's whole mip chain in float RGB is about 64 MB,
// so a head's few maps stay resident and no lookup waits on a reload.
constexpr float kCacheMegabytes = 512.0f;
// An alpha map's finest level, resident: a cutout's test reads it on every candidate hit of
// every ray (no footprint, cutout.h), where the TextureSystem's per-lookup cost (its tile cache,
// its mip selection) was about 5 % of a preview frame.
struct AlphaRaster {
  int width = 0, height = 0;
  std::vector<float> alpha;  // row-major, top row first; empty: the file has no alpha (opaque)

  explicit AlphaRaster(const std::string& file) {
    auto in = OIIO::ImageInput::open(file);
    if (!in) throw std::runtime_error("texture " + file + ": cannot be read (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels < 4) return;  // glTF: a base colour map without alpha is opaque
    width = spec.width;
    height = spec.height;
    alpha.resize(static_cast<std::size_t>(width) * height);
    if (!in->read_image(0, 0, 3, 4, OIIO::TypeFloat, alpha.data()))
      throw std::runtime_error("texture " + file + ": cannot be read (" + in->geterror() + ")");
  }

  // Bilinear between the four texel centres around (u, v), wrapped periodically: what the
  // TextureSystem's bilinear lookup at the finest level gives.
  float at(const Imath::V2f& uv) const {
    if (alpha.empty()) return 1.0f;
    const float x = uv.x * static_cast<float>(width) - 0.5f, y = uv.y * static_cast<float>(height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float ax = x - fx, ay = y - fy;
    const auto wrap = [](float i, int n) {
      const int m = static_cast<int>(std::fmod(i, static_cast<float>(n)));
      return m < 0 ? m + n : m;
    };
    const int x0 = wrap(fx, width), x1 = (x0 + 1) % width, y0 = wrap(fy, height), y1 = (y0 + 1) % height;
    const auto texel = [&](int px, int py) { return alpha[static_cast<std::size_t>(py) * width + px]; };
    return (1.0f - ay) * ((1.0f - ax) * texel(x0, y0) + ax * texel(x1, y0)) +
           ay * ((1.0f - ax) * texel(x0, y1) + ax * texel(x1, y1));
  }
};
}  // namespace

struct TextureSet::Impl {
  TextureSystem* system = nullptr;
  std::vector<TextureSystem::TextureHandle*> handles;
  std::vector<std::optional<DisplayProcessor>> to_working;  // colour maps only
  std::vector<bool> grey;  // a one-channel colour map
  std::vector<std::optional<AlphaRaster>> alpha;  // alpha maps only
  ~Impl() {
    if (system) TextureSystem::destroy(system);
  }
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
  // A system of our own (not the process-wide shared one), so its settings are ours alone.
  impl_->system = TextureSystem::create(false);
  impl_->system->attribute("automip", 1);
  impl_->system->attribute("max_memory_MB", kCacheMegabytes);
  for (const TextureMap& map : maps_) {
    const std::string name = map.file.string();
    if (map.empty()) throw std::invalid_argument("TextureSet: a map without a file");
    const ustring file(name);
    int exists = 0;
    if (!impl_->system->get_texture_info(file, 0, ustring("exists"), OIIO::TypeInt, &exists) || !exists)
      throw std::runtime_error("texture " + name + ": cannot be read (" + impl_->system->geterror() + ")");
    int channels = 0;
    impl_->system->get_texture_info(file, 0, ustring("channels"), OIIO::TypeInt, &channels);
    if (channels < (map.kind == TextureMap::Kind::green ? 2 : 1))
      throw std::runtime_error("texture " + name + ": has no green channel for roughness");
    if (map.kind == TextureMap::Kind::blue && channels < 3)
      throw std::runtime_error("texture " + name + ": has no blue channel for metallic");
    if (map.kind == TextureMap::Kind::vector && channels < 3)
      throw std::runtime_error("texture " + name + ": has fewer than three channels for a normal map");
    impl_->handles.push_back(impl_->system->get_texture_handle(file));
    impl_->grey.push_back(channels == 1);
    impl_->alpha.emplace_back();
    if (map.kind == TextureMap::Kind::alpha) impl_->alpha.back().emplace(name);
    if (map.kind == TextureMap::Kind::color) {
      const char* space = nullptr;
      impl_->system->get_texture_info(file, 0, ustring("oiio:ColorSpace"), OIIO::TypeString, &space);
      // A file that names no colour space is taken as the working space (scene-linear).
      impl_->to_working.emplace_back(colors.to_working_processor(space && *space ? space : colors.working_space()));
    } else {
      impl_->to_working.emplace_back(std::nullopt);
    }
  }
}

Imath::V3f TextureSet::lookup(std::size_t i, const Imath::V2f& st, float width) const {
  const TextureMap& map = maps_[i];
  const Imath::V2f uv = map.image_coordinates(st);
  if (const auto& alpha = impl_->alpha[i]) return Imath::V3f(alpha->at(uv));
  const float ds = width * std::abs(map.scale.x), dt = width * std::abs(map.scale.y);
  OIIO::TextureOpt opt;
  opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
  // Bilinear within a level (OIIO's default, smart bicubic, reaches two texels out: a sharp
  // edge in a map would ring and leak across a UV island's border fill).
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;
  opt.firstchannel = map.kind == TextureMap::Kind::green  ? 1
                     : map.kind == TextureMap::Kind::blue ? 2 : 0;
  const bool data = map.kind != TextureMap::Kind::color;
  const bool vector = map.kind == TextureMap::Kind::vector;
  const bool one = (data && !vector) || impl_->grey[i];
  float rgb[3] = {0.0f, 0.0f, 0.0f};
  impl_->system->texture(impl_->handles[i], nullptr, opt, uv.x, uv.y, ds, 0.0f, 0.0f, dt, one ? 1 : 3, rgb);
  if (one) rgb[1] = rgb[2] = rgb[0];
  if (data) return {rgb[0], rgb[1], rgb[2]};
  if (const auto& to = impl_->to_working[i]) to->apply(rgb, 1);
  return {rgb[0], rgb[1], rgb[2]};
}

}  // namespace mien::render
