// A user head's own materials (mien/character_mesh.h, character_looks): a glTF material that
// looks/materials.json does not name renders with the file's metallic-roughness factors, times
// its metallic-roughness texture (green roughness, blue metallic), its colour converted from
// glTF's linear sRGB to ACEScg.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "anim/face/character.h"
#include "mien/character_mesh.h"
#include "test_util.h"

namespace mien::cli {
namespace {

using Imath::V3f;
namespace fs = std::filesystem;

// A 16x1 RGB PNG: the quad's left half reads `left` (8-bit codes), its right half `right`; eight
// texels each, so bilinear filtering blends them only within 1/32 of the halves' borders.
void write_png(const fs::path& file, const std::array<int, 3>& left, const std::array<int, 3>& right) {
  OIIO::ImageBuf image(OIIO::ImageSpec(16, 1, 3, OIIO::TypeDesc::UINT8));
  for (int x = 0; x < 16; ++x) {
    const std::array<int, 3>& code = x < 8 ? left : right;
    const float rgb[3] = {code[0] / 255.0f, code[1] / 255.0f, code[2] / 255.0f};
    image.setpixel(x, 0, 0, rgb);
  }
  ASSERT_TRUE(image.write(file.string()));
}

// A 0.2-unit square in the XZ plane facing +Y (under testing::overhead_scene's camera), s along
// x, one material named `material` with the given pbrMetallicRoughness; its buffer beside it.
fs::path write_quad(const fs::path& dir, const nlohmann::json& pbr, const std::string& material = "brushed_steel") {
  const float positions[4][3] = {{-0.1f, 0.0f, -0.1f}, {0.1f, 0.0f, -0.1f}, {0.1f, 0.0f, 0.1f}, {-0.1f, 0.0f, 0.1f}};
  const float uvs[4][2] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
  const std::uint16_t indices[6] = {0, 2, 1, 0, 3, 2};
  std::ofstream bin(dir / "quad.bin", std::ios::binary);
  bin.write(reinterpret_cast<const char*>(positions), sizeof positions);
  bin.write(reinterpret_cast<const char*>(uvs), sizeof uvs);
  bin.write(reinterpret_cast<const char*>(indices), sizeof indices);
  bin.close();
  nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"uri", "quad.bin"}, {"byteLength", sizeof positions + sizeof uvs + sizeof indices}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof positions}},
        {{"buffer", 0}, {"byteOffset", sizeof positions}, {"byteLength", sizeof uvs}},
        {{"buffer", 0}, {"byteOffset", sizeof positions + sizeof uvs}, {"byteLength", sizeof indices}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"},
         {"min", {-0.1, 0.0, -0.1}}, {"max", {0.1, 0.0, 0.1}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
        {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
      {"materials", {{{"name", material}, {"pbrMetallicRoughness", pbr}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}}}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0},
      {"images", {{{"uri", "metallic_roughness.png"}}}},
      {"textures", {{{"source", 0}}}}};
  const fs::path file = dir / "quad.gltf";
  std::ofstream(file) << gltf.dump();
  return file;
}

render::FrameImage render_quad(const fs::path& gltf, const render::SceneDescription& scene, int spp) {
  anim::Character c;
  anim::load_character_mesh(gltf, c);
  const render::MaterialLibrary looks =
      character_looks(c, render::MaterialLibrary::load(render::MaterialLibrary::default_path()));
  render::Renderer r(render_topology(c), looks, scene, render::testing::tiny_preset(32, 32, spp, 0, 4));
  return r.render(c.positions, 0);
}

// Mean of channel c over the columns [x0, x1) of the middle rows. The quad spans pixels 7-24;
// columns 10-13 read the texture's left half and 19-22 its right, away from where the pixel
// filter (3 pixels wide) and the texture's wrap blend them.
double mean(const render::FrameImage& image, int c, int x0, int x1) {
  double sum = 0.0;
  int n = 0;
  for (int y = 10; y < 22; ++y)
    for (int x = x0; x < x1; ++x, ++n) sum += image.beauty[3 * (static_cast<std::size_t>(y) * 32 + x) + c];
  return sum / n;
}

// glTF's linear sRGB to ACEScg (the Bradford-adapted Rec.709 to AP1 matrix, written out here).
V3f acescg_from_linear_srgb(const V3f& c) {
  return {0.613097f * c.x + 0.339523f * c.y + 0.047379f * c.z, 0.070194f * c.x + 0.916354f * c.y + 0.013452f * c.z,
          0.020616f * c.x + 0.109570f * c.y + 0.869815f * c.z};
}

// A furnace (uniform environment of radiance 1, the light turned away), seen head-on: the metal
// half (texture blue 255) reflects its base colour (F0 = base colour, no diffuse); the dielectric
// half (blue 0) reflects its diffuse base, base colour (1 - 0.04), plus the specular's 0.04.
TEST(CharacterLooks, AUsersMetallicRoughnessMaterialRendersWithItsFactorsAndTexture) {
  const fs::path dir = render::testing::scratch_dir("own_material_metal");
  write_png(dir / "metallic_roughness.png", {0, 255, 255}, {0, 255, 0});
  const V3f factor(0.9f, 0.2f, 0.05f);
  const fs::path gltf = write_quad(dir, {{"baseColorFactor", {factor.x, factor.y, factor.z, 1.0}},
                                         {"metallicFactor", 1.0},
                                         {"roughnessFactor", 0.3},
                                         {"metallicRoughnessTexture", {{"index", 0}}}});
  render::SceneDescription scene = render::testing::overhead_scene();
  scene.lights[0].center = {0.0f, 100.0f, 0.0f};
  scene.lights[0].look_at = {0.0f, 200.0f, 0.0f};  // faces away
  scene.environment.top = scene.environment.bottom = V3f(1.0f);
  const render::FrameImage image = render_quad(gltf, scene, 64);
  const V3f base = acescg_from_linear_srgb(factor);
  for (int c = 0; c < 3; ++c) {
    const double metal = mean(image, c, 10, 14), dielectric = mean(image, c, 19, 23);
    const double want_dielectric = base[c] * 0.96 + 0.04;
    std::printf("channel %d: metal %.4f (base %.4f), dielectric %.4f (%.4f)\n", c, metal, base[c], dielectric, want_dielectric);
    // GGX at roughness 0.3 loses about 1 % to its missing multiple scattering.
    EXPECT_NEAR(metal, base[c], 0.03 * base[c] + 0.002) << c;
    EXPECT_NEAR(dielectric, want_dielectric, 0.03 * want_dielectric) << c;
  }
  EXPECT_GT(mean(image, 2, 19, 23), 1.3 * mean(image, 2, 10, 14));  // the metal's reflection is coloured
}

// Roughness read through the texture's green, times roughnessFactor: a white metal under a light
// 45 degrees off the camera's mirror direction shows it where it is rough (green 255: roughness
// 1) and reflects the dark environment where it is smooth (green 13: roughness 0.05).
TEST(CharacterLooks, RoughnessComesFromTheTexturesGreen) {
  const fs::path dir = render::testing::scratch_dir("own_material_roughness");
  write_png(dir / "metallic_roughness.png", {0, 255, 255}, {0, 13, 255});
  const fs::path gltf = write_quad(dir, {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}},
                                         {"metallicFactor", 1.0},
                                         {"roughnessFactor", 1.0},
                                         {"metallicRoughnessTexture", {{"index", 0}}}});
  render::SceneDescription scene = render::testing::overhead_scene();
  scene.lights[0].center = {5.0f, 5.0f, 0.0f};
  scene.lights[0].look_at = {0.0f, 0.0f, 0.0f};
  scene.lights[0].width = scene.lights[0].height = 1.0f;
  scene.lights[0].radiance = V3f(100.0f);  // about 0.15 reflected where rough
  const render::FrameImage image = render_quad(gltf, scene, 16);
  const double rough = mean(image, 1, 10, 14), smooth = mean(image, 1, 19, 23);
  std::printf("rough %.5f, smooth %.5f\n", rough, smooth);
  EXPECT_GT(rough, 0.05);
  EXPECT_LT(smooth, 0.05 * rough);
}

// A material the look names keeps the look's constants (the ICT head's skin), whatever the
// file's factors say; the unknown one gets them.
TEST(CharacterLooks, TheLooksMaterialsKeepTheirConstants) {
  const fs::path dir = render::testing::scratch_dir("own_material_known");
  write_png(dir / "metallic_roughness.png", {0, 255, 255}, {0, 255, 255});
  anim::Character c;
  anim::load_character_mesh(write_quad(dir, {{"metallicFactor", 0.7}}, "skin"), c);
  const render::MaterialLibrary look = render::MaterialLibrary::load(render::MaterialLibrary::default_path());
  const render::Material& skin = character_looks(c, look).find("skin");
  EXPECT_EQ(skin.metallic, 0.0f);
  EXPECT_EQ(skin.base_color, look.find("skin").base_color);
  EXPECT_EQ(skin.metallic_map, -1);
  c = anim::Character{};
  anim::load_character_mesh(write_quad(dir, {{"metallicFactor", 0.7}, {"roughnessFactor", 0.4}}, "chrome"), c);
  const render::Material& chrome = character_looks(c, look).find("chrome");
  EXPECT_FLOAT_EQ(chrome.metallic, 0.7f);
  EXPECT_FLOAT_EQ(chrome.roughness, 0.4f);
  EXPECT_NEAR(chrome.base_color.x, 1.0f, 1e-4f);  // glTF's default white
  EXPECT_EQ(chrome.roughness_map, -1);            // no texture given
}

}  // namespace
}  // namespace mien::cli
