// A user head's own materials (mien/character_mesh.h, character_looks): a glTF material that
// looks/materials.json does not name renders with the file's metallic-roughness factors, times
// its metallic-roughness texture (green roughness, blue metallic), its colour converted from
// glTF's linear sRGB to ACEScg; and any material with its normal, occlusion and emissive maps.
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
// x and t along +z (the image's top towards -z), one material named `material` with the given
// pbrMetallicRoughness and further fields (`detail`: normalTexture, ...); its buffer beside it.
// Texture 0 is metallic_roughness.png, texture 1 detail.png.
fs::path write_quad(const fs::path& dir, const nlohmann::json& pbr, const std::string& material = "brushed_steel",
                    const nlohmann::json& detail = nlohmann::json::object()) {
  const float positions[4][3] = {{-0.1f, 0.0f, -0.1f}, {0.1f, 0.0f, -0.1f}, {0.1f, 0.0f, 0.1f}, {-0.1f, 0.0f, 0.1f}};
  const float uvs[4][2] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
  const std::uint16_t indices[6] = {0, 2, 1, 0, 3, 2};
  std::ofstream bin(dir / "quad.bin", std::ios::binary);
  bin.write(reinterpret_cast<const char*>(positions), sizeof positions);
  bin.write(reinterpret_cast<const char*>(uvs), sizeof uvs);
  bin.write(reinterpret_cast<const char*>(indices), sizeof indices);
  bin.close();
  nlohmann::json fields = detail;
  fields["name"] = material;
  fields["pbrMetallicRoughness"] = pbr;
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
      {"materials", {fields}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}}}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0},
      {"images", {{{"uri", "metallic_roughness.png"}}, {{"uri", "detail.png"}}}},
      {"textures", {{{"source", 0}}, {{"source", 1}}}}};
  const fs::path file = dir / "quad.gltf";
  std::ofstream(file) << gltf.dump();
  return file;
}

render::FrameImage render_quad(const fs::path& gltf, const render::SceneDescription& scene, int spp, int depth = 4) {
  anim::Character c;
  anim::load_character_mesh(gltf, c);
  const render::MaterialLibrary looks =
      character_looks(c, render::MaterialLibrary::load(render::MaterialLibrary::default_path()));
  render::Renderer r(render_topology(c), looks, scene, render::testing::tiny_preset(32, 32, spp, 0, depth));
  return r.render(c.positions, 0);
}

// Mean of channel c of `layer` (the beauty unless given) over the columns [x0, x1) of the middle
// rows. The quad spans pixels 7-24; columns 10-13 read the texture's left half and 19-22 its
// right, away from where the pixel filter (3 pixels wide) and the texture's wrap blend them.
double mean(const render::FrameImage& image, int c, int x0, int x1, const std::vector<float>* layer = nullptr) {
  const std::vector<float>& values = layer ? *layer : image.beauty;
  double sum = 0.0;
  int n = 0;
  for (int y = 10; y < 22; ++y)
    for (int x = x0; x < x1; ++x, ++n) sum += values[3 * (static_cast<std::size_t>(y) * 32 + x) + c];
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

// A tangent-space normal map (normalTexture, data: no colour conversion) tilts the shading
// normal in the tangent frame generated from the texture coordinates (+s is +x here, the
// image's top -z): the left half's texels lean 45 degrees towards -s, the right half's towards
// +s; under a light low on the +x side the right half is the brighter, and the normal layer
// shows the tilt. A map whose green leans the other way (towards the image's top) tilts
// towards -z, and normalTexture.scale 0 leaves the normal flat.
TEST(CharacterLooks, ANormalMapTiltsTheShadingNormal) {
  const fs::path dir = render::testing::scratch_dir("own_material_normal_map");
  write_png(dir / "detail.png", {38, 128, 217}, {217, 128, 217});  // (2 code / 255 - 1): (-+0.7, 0, 0.7)
  const nlohmann::json pbr = {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
  render::SceneDescription scene = render::testing::overhead_scene();
  scene.lights[0].center = {5.0f, 2.0f, 0.0f};  // 22 degrees above the +x horizon
  scene.lights[0].look_at = {0.0f, 0.0f, 0.0f};
  scene.lights[0].radiance = V3f(20.0f);
  const render::FrameImage flat = render_quad(write_quad(dir, pbr), scene, 16);
  const render::FrameImage mapped = render_quad(write_quad(dir, pbr, "brushed_steel", {{"normalTexture", {{"index", 1}}}}), scene, 16);
  const double flat_left = mean(flat, 1, 10, 14), flat_right = mean(flat, 1, 19, 23);
  const double left = mean(mapped, 1, 10, 14), right = mean(mapped, 1, 19, 23);
  std::printf("flat %.4f %.4f, mapped: left %.4f right %.4f\n", flat_left, flat_right, left, right);
  // Lambert: cos to the light goes from sin 22 = 0.37 (flat) to cos(68 - 45) = 0.92 (towards it)
  // and to 0 (away: 45 + 68 > 90).
  EXPECT_NEAR(flat_left, flat_right, 0.05 * flat_right);
  EXPECT_GT(right, 2.0 * flat_right);
  EXPECT_LT(left, 0.1 * flat_left);
  EXPECT_NEAR(mean(mapped, 0, 19, 23, &mapped.normal), 0.7, 0.05);
  EXPECT_NEAR(mean(mapped, 0, 10, 14, &mapped.normal), -0.7, 0.05);
  EXPECT_NEAR(mean(mapped, 1, 19, 23, &mapped.normal), 0.7, 0.05);

  write_png(dir / "detail.png", {128, 217, 217}, {128, 217, 217});  // green: towards the image's top
  const render::FrameImage up = render_quad(write_quad(dir, pbr, "brushed_steel", {{"normalTexture", {{"index", 1}}}}), scene, 4);
  EXPECT_NEAR(mean(up, 2, 10, 23, &up.normal), -0.7, 0.05);  // the image's top is -z
  EXPECT_NEAR(mean(up, 0, 10, 23, &up.normal), 0.0, 0.05);
  const render::FrameImage unscaled =
      render_quad(write_quad(dir, pbr, "brushed_steel", {{"normalTexture", {{"index", 1}, {"scale", 0.0}}}}), scene, 4);
  EXPECT_NEAR(mean(unscaled, 1, 10, 23, &unscaled.normal), 1.0, 1e-4);
}

// emissiveTexture (sRGB) times emissiveFactor (linear sRGB, converted to ACEScg) adds radiance
// where nothing lights the quad: the left half (white) shows the factor, the right (black)
// nothing; the emission layer holds it, and a quad without emission stays black.
TEST(CharacterLooks, EmissionAddsRadianceInAnUnlitScene) {
  const fs::path dir = render::testing::scratch_dir("own_material_emissive");
  write_png(dir / "detail.png", {255, 255, 255}, {0, 0, 0});
  const nlohmann::json pbr = {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 0.0}};
  render::SceneDescription scene = render::testing::overhead_scene();
  scene.lights.clear();  // unlit: no light, a black environment
  const V3f factor(1.0f, 0.5f, 0.25f);
  const render::FrameImage lit = render_quad(
      write_quad(dir, pbr, "lamp", {{"emissiveFactor", {factor.x, factor.y, factor.z}}, {"emissiveTexture", {{"index", 1}}}}),
      scene, 4);
  const V3f want = acescg_from_linear_srgb(factor);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mean(lit, c, 10, 14), want[c], 0.01 * want[c]) << c;
    EXPECT_NEAR(mean(lit, c, 10, 14, &lit.emission), want[c], 0.01 * want[c]) << c;
    EXPECT_NEAR(mean(lit, c, 19, 23), 0.0, 1e-6) << c;
  }
  // glTF's default emissiveFactor (black) emits nothing; a light of no radiance leaves it unlit.
  render::SceneDescription dark = render::testing::overhead_scene();
  dark.lights[0].radiance = V3f(0.0f);
  const render::FrameImage off = render_quad(write_quad(dir, pbr, "lamp", {{"emissiveTexture", {{"index", 1}}}}), dark, 4);
  EXPECT_TRUE(off.emission.empty());
  EXPECT_EQ(mean(off, 0, 10, 14), 0.0);
}

// occlusionTexture (red, data) times its strength scales the ambient and indirect light (here
// a uniform environment) and leaves the area light's direct light as it is: with the left half
// fully occluded it renders as under the light alone, sample for sample; the right half
// (unoccluded) as under both; at strength 0.5 the left half keeps half the ambient light.
TEST(CharacterLooks, OcclusionDarkensOnlyIndirectLight) {
  const fs::path dir = render::testing::scratch_dir("own_material_occlusion");
  write_png(dir / "detail.png", {0, 0, 0}, {255, 255, 255});
  const nlohmann::json pbr = {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.5}};
  render::SceneDescription direct = render::testing::overhead_scene();
  direct.lights[0].center = {2.0f, 3.0f, 1.0f};
  direct.lights[0].look_at = {0.0f, 0.0f, 0.0f};
  direct.lights[0].radiance = V3f(4.0f);
  render::SceneDescription both = direct;
  both.environment.top = both.environment.bottom = V3f(0.5f);
  const fs::path plain = write_quad(dir, pbr);
  const render::FrameImage d = render_quad(plain, direct, 16), a = render_quad(plain, both, 16);
  const render::FrameImage occluded = render_quad(write_quad(dir, pbr, "brushed_steel", {{"occlusionTexture", {{"index", 1}}}}), both, 16);
  const render::FrameImage half =
      render_quad(write_quad(dir, pbr, "brushed_steel", {{"occlusionTexture", {{"index", 1}, {"strength", 0.5}}}}), both, 16);
  for (int c = 0; c < 3; ++c) {
    const double direct_left = mean(d, c, 10, 14), all_left = mean(a, c, 10, 14);
    std::printf("channel %d: direct %.4f, with ambient %.4f, occluded %.4f, half %.4f\n", c, direct_left, all_left,
                mean(occluded, c, 10, 14), mean(half, c, 10, 14));
    EXPECT_GT(all_left, direct_left + 0.2);  // the environment adds light
    EXPECT_NEAR(mean(occluded, c, 10, 14), direct_left, 1e-5) << c;
    EXPECT_NEAR(mean(occluded, c, 19, 23), mean(a, c, 19, 23), 1e-5) << c;
    EXPECT_NEAR(mean(half, c, 10, 14), 0.5 * (direct_left + all_left), 0.01 * all_left) << c;
  }
}

}  // namespace
}  // namespace mien::cli
