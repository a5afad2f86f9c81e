// Material maps: a UV-mapped quad shows its texture's values where they should land, converted
// from the file's colour space (sRGB for a PNG) to ACEScg.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <tbb/global_control.h>

#include <cmath>

#include "test_util.h"

namespace mien::render {
namespace {

using testing::overhead_scene;
using testing::scratch_dir;
using testing::tiny_preset;

// The sRGB curve's inverse (IEC 61966-2-1), here as the test's own route to the expected value.
float srgb_to_linear(float code) {
  return code <= 0.04045f ? code / 12.92f : std::pow((code + 0.055f) / 1.055f, 2.4f);
}

// An 8x8 PNG of four grey quadrants (8-bit codes: top-left 32, top-right 96, bottom-left 160,
// bottom-right 224).
std::filesystem::path quadrant_png(const std::filesystem::path& dir) {
  OIIO::ImageBuf image(OIIO::ImageSpec(8, 8, 3, OIIO::TypeDesc::UINT8));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const float code = static_cast<float>((y < 4 ? (x < 4 ? 32 : 96) : (x < 4 ? 160 : 224))) / 255.0f;
      const float rgb[3] = {code, code, code};
      image.setpixel(x, y, rgb);
    }
  const auto file = dir / "quadrants.png";
  EXPECT_TRUE(image.write(file.string()));
  return file;
}

// A 0.1-unit square in the XZ plane facing the overhead camera (image right +x, image top -z),
// its texture coordinates (0, 0) at the image's top-left corner.
ProceduralMesh mapped_quad() {
  ProceduralMesh m = plane_xz(0.05f);
  m.topology.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // vertices -x-z, +x-z, +x+z, -x+z
  m.topology.triangle_uvs = m.topology.triangles;
  return m;
}

TEST(Maps, AUvMappedQuadShowsItsTextureInAcescg) {
  const auto dir = scratch_dir("maps");
  MaterialLibrary looks;
  Material skin;
  skin.name = "skin";
  skin.base_color = Imath::V3f(1.0f, 0.0f, 0.0f);  // red where the map would not be read
  looks.add(skin);
  TextureMap map;
  map.file = quadrant_png(dir);
  looks.set_maps("skin", map, TextureMap{});
  const ProceduralMesh quad = mapped_quad();
  Renderer r(quad.topology, looks, overhead_scene(), tiny_preset(32, 32, 4, 0, 1));
  const FrameImage image = r.render(quad.positions, 0);
  // The quadrants' centres (x, z = +-0.025) land 4.6 pixels either side of the image's centre.
  const struct { int x, y, code; } expected[] = {{11, 11, 32}, {20, 11, 96}, {11, 20, 160}, {20, 20, 224}};
  for (const auto& e : expected) {
    const std::size_t i = static_cast<std::size_t>(e.y) * 32 + static_cast<std::size_t>(e.x);
    const float want = srgb_to_linear(static_cast<float>(e.code) / 255.0f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.albedo[3 * i + c], want, 2e-3f) << e.x << "," << e.y << " channel " << c;
  }
  std::filesystem::remove_all(dir);
}

// A map's KHR_texture_transform moves what lands where: scale 0.5 in s reads only the map's
// left half, so the right of the quad shows the top-left and bottom-left quadrants again.
TEST(Maps, TheTextureTransformScalesTheCoordinates) {
  const auto dir = scratch_dir("maps_transform");
  MaterialLibrary looks = testing::grey_library();
  TextureMap map;
  map.file = quadrant_png(dir);
  map.scale = Imath::V2f(0.5f, 1.0f);
  looks.set_maps("skin", map, TextureMap{});
  const ProceduralMesh quad = mapped_quad();
  Renderer r(quad.topology, looks, overhead_scene(), tiny_preset(32, 32, 4, 0, 1));
  const FrameImage image = r.render(quad.positions, 0);
  EXPECT_NEAR(image.albedo[3 * (11 * 32 + 11)], srgb_to_linear(32.0f / 255.0f), 2e-3f);  // s 0.125: top-left
  EXPECT_NEAR(image.albedo[3 * (11 * 32 + 20)], srgb_to_linear(32.0f / 255.0f), 2e-3f);  // s 0.375: top-left
  EXPECT_NEAR(image.albedo[3 * (20 * 32 + 20)], srgb_to_linear(160.0f / 255.0f), 2e-3f);
  std::filesystem::remove_all(dir);
}

// The footprint picks the MIP level: a 16x16 data map of one-texel black and white checks
// reads a texel's own value at a texel centre with no footprint, the checks' mean (0.5, where
// two texels average) with a footprint of two texels or more, and between them a blend of the
// finest level and the next (1.5 texels: half each, 0.75 at a white texel).
TEST(Maps, TheFootprintFiltersOverCoarserLevels) {
  const auto dir = scratch_dir("maps_footprint");
  OIIO::ImageBuf image(OIIO::ImageSpec(16, 16, 1, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const float v = static_cast<float>((x + y) % 2);
      image.setpixel(x, y, &v);
    }
  const auto file = dir / "checks.exr";
  ASSERT_TRUE(image.write(file.string()));
  TextureMap map;
  map.file = file;
  map.kind = TextureMap::Kind::red;
  const TextureSet maps({map}, ColorConfig(ColorConfig::default_path()));
  const Imath::V2f white((1.0f + 0.5f) / 16.0f, 0.5f / 16.0f);  // texel (1, 0)
  const Imath::V2f black(0.5f / 16.0f, 0.5f / 16.0f);           // texel (0, 0)
  EXPECT_FLOAT_EQ(maps.lookup(0, white, 0.0f).x, 1.0f);
  EXPECT_FLOAT_EQ(maps.lookup(0, black, 0.0f).x, 0.0f);
  EXPECT_FLOAT_EQ(maps.lookup(0, white, 1.0f / 16.0f).x, 1.0f);  // one texel: the finest level
  EXPECT_FLOAT_EQ(maps.lookup(0, white, 1.5f / 16.0f).x, 0.75f);
  EXPECT_FLOAT_EQ(maps.lookup(0, white, 2.0f / 16.0f).x, 0.5f);
  EXPECT_FLOAT_EQ(maps.lookup(0, black, 8.0f / 16.0f).x, 0.5f);
  EXPECT_FLOAT_EQ(maps.lookup(0, black, 4.0f).x, 0.5f);  // wider than the map: its 1x1 level
  std::filesystem::remove_all(dir);
}

TEST(Maps, AMissingFileOrMissingTexCoordsIsRefused) {
  const auto dir = scratch_dir("maps_missing");
  MaterialLibrary looks = testing::grey_library();
  TextureMap map;
  map.file = dir / "nowhere.png";
  looks.set_maps("skin", map, TextureMap{});
  const ProceduralMesh quad = mapped_quad();
  try {
    Renderer r(quad.topology, looks, overhead_scene(), tiny_preset());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.png"), std::string::npos) << e.what();
  }
  map.file = quadrant_png(dir);
  MaterialLibrary mapped = testing::grey_library();
  mapped.set_maps("skin", map, TextureMap{});
  ProceduralMesh bare = plane_xz(0.05f);
  EXPECT_THROW(Renderer(bare.topology, mapped, overhead_scene(), tiny_preset()), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

// A cutout (glTF alphaMode MASK, cutout.h): a quad whose RGBA map is opaque in its left half
// and a hole in its right half covers the pixels of the quad's left half only (alpha 1 there, 0
// over the hole: the camera's samples pass through). Bit-identical on one and two threads.
TEST(Maps, ACutoutIsAHoleWhereItsAlphaIsBelowTheCutoff) {
  const auto dir = scratch_dir("maps_cutout");
  OIIO::ImageBuf image(OIIO::ImageSpec(8, 8, 4, OIIO::TypeDesc::UINT8));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const float rgba[4] = {0.2f, 0.2f, 0.2f, x < 4 ? 1.0f : 0.0f};
      image.setpixel(x, y, rgba);
    }
  const auto file = dir / "half.png";
  ASSERT_TRUE(image.write(file.string()));
  MaterialLibrary looks = testing::grey_library();
  TextureMap map;
  map.file = file;
  looks.set_maps("skin", map, TextureMap{}, map, 0.5f);
  const ProceduralMesh quad = mapped_quad();
  const auto render = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    Renderer r(quad.topology, looks, overhead_scene(), tiny_preset(32, 32, 4, 0, 1));
    return r.render(quad.positions, 0);
  };
  const FrameImage one = render(1), two = render(2);
  EXPECT_EQ(one.beauty, two.beauty);
  EXPECT_EQ(one.alpha, two.alpha);
  // The quad spans pixels 7-24 (0.1 units under the overhead camera); its left half 7-15 is
  // solid, its right half 16-24 a hole.
  for (int y = 9; y < 23; ++y) {
    EXPECT_EQ(one.alpha[static_cast<std::size_t>(y) * 32 + 11], 1.0f) << y;
    EXPECT_EQ(one.alpha[static_cast<std::size_t>(y) * 32 + 20], 0.0f) << y;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mien::render
