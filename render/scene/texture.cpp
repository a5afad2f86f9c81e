#include "render/scene/texture.h"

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
}  // namespace

struct TextureSet::Impl {
  TextureSystem* system = nullptr;
  std::vector<TextureSystem::TextureHandle*> handles;
  std::vector<std::optional<DisplayProcessor>> to_working;  // colour maps only
  std::vector<bool> grey;  // a one-channel colour map
  std::vector<bool> has_alpha;  // a fourth channel
  ~Impl() {
    if (system) TextureSystem::destroy(system);
  }
};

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
    impl_->handles.push_back(impl_->system->get_texture_handle(file));
    impl_->grey.push_back(channels == 1);
    impl_->has_alpha.push_back(channels >= 4);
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
  if (map.kind == TextureMap::Kind::alpha && !impl_->has_alpha[i]) return Imath::V3f(1.0f);  // glTF: opaque
  const float c = std::cos(map.rotation), s = std::sin(map.rotation);
  const Imath::V2f scaled(st.x * map.scale.x, st.y * map.scale.y);
  // KHR_texture_transform's rotation: counter-clockwise in the image (t down).
  const Imath::V2f uv(map.offset.x + c * scaled.x + s * scaled.y, map.offset.y - s * scaled.x + c * scaled.y);
  const float ds = width * std::abs(map.scale.x), dt = width * std::abs(map.scale.y);
  OIIO::TextureOpt opt;
  opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
  // Bilinear within a level (OIIO's default, smart bicubic, reaches two texels out: a sharp
  // edge in a map would ring and leak across a UV island's border fill).
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;
  opt.firstchannel = map.kind == TextureMap::Kind::green  ? 1
                     : map.kind == TextureMap::Kind::blue ? 2
                     : map.kind == TextureMap::Kind::alpha ? 3 : 0;
  const bool data = map.kind != TextureMap::Kind::color;
  const bool one = data || impl_->grey[i];
  float rgb[3] = {0.0f, 0.0f, 0.0f};
  impl_->system->texture(impl_->handles[i], nullptr, opt, uv.x, uv.y, ds, 0.0f, 0.0f, dt, one ? 1 : 3, rgb);
  if (one) rgb[1] = rgb[2] = rgb[0];
  if (data) return Imath::V3f(rgb[0]);
  if (const auto& to = impl_->to_working[i]) to->apply(rgb, 1);
  return {rgb[0], rgb[1], rgb[2]};
}

}  // namespace mien::render
