// mien_ictbuild ASSET_DIR LAYOUT OUT.gltf OUT.keypoints.json: converts the ICT-FaceKit head into
// Mien's default character at build time (docs/character.md), with its skin maps beside the glTF
// (skin_albedo.exr, skin_roughness.exr: tiled, mipmapped; docs/LOOK.md "Skin maps") and the lash
// cards' strands (lashes.exr, RGBA; docs/LOOK.md "Lashes").
#include "base/data_path.h"
#include "base/input_error.h"
#include "base/temporary_file.h"
#include "anim/face/builders/ict_head.h"
#include "anim/face/builders/lash_map.h"
#include "anim/face/builders/skin_maps.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cstdio>
#include <exception>
#include <stdexcept>

namespace {

// One map as a tiled, mipmapped OpenEXR (32-bit float, zip) written atomically; `channels`
// floats per texel, named `names`. Float, not half: OIIO 2.4 as Debian builds it converts a
// half texel in software on every lookup, 12 % of a preview frame's CPU (docs/BENCHMARKS.md,
// "The preview preset after the merges"); the maps are build outputs, not shipped.
void write_map(const std::filesystem::path& file, int width, int height, const std::vector<float>& texels,
               const std::vector<std::string>& names, const char* colorspace) {
  OIIO::ImageSpec spec(width, height, static_cast<int>(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  OIIO::ImageBuf image(spec, const_cast<float*>(texels.data()));
  OIIO::ImageSpec config;
  config.tile_width = config.tile_height = 64;
  config.format = OIIO::TypeDesc::FLOAT;
  config.attribute("compression", "zip");
  config.attribute("oiio:ColorSpace", colorspace);
  config.attribute("maketx:filtername", "lanczos3");  // sharper mip levels than a box
  mien::write_atomically(file, [&](const std::filesystem::path& temporary) {
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, image, temporary.string(), config))
      throw std::runtime_error(file.string() + ": " + OIIO::geterror());
  });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: mien_ictbuild ASSET_DIR LAYOUT.json OUT.gltf OUT.keypoints.json\n");
    return 2;
  }
  try {
    using namespace mien;
    using namespace mien::anim;
    const IctAsset asset = read_ict_asset(argv[1]);
    std::vector<std::string> skipped;
    const IctCharacter head = build_ict_character(asset, load_keypoint_layout(argv[2]), &skipped);
    // The skin maps, and the skin and lips reading them (the lips' border then lies in the
    // maps, not at the material boundary).
    const std::filesystem::path dir = std::filesystem::absolute(argv[3]).parent_path();
    const SkinMaps maps = paint_skin_maps(head.character, head.landmarks, default_skin_map_rules(),
                                          data_path("looks/materials.json"));
    std::vector<float> metallic_roughness(3 * maps.roughness.size(), 0.0f);  // glTF: roughness in green
    for (std::size_t i = 0; i < maps.roughness.size(); ++i) metallic_roughness[3 * i + 1] = maps.roughness[i];
    write_map(dir / "skin_albedo.exr", maps.width, maps.height, maps.albedo, {"R", "G", "B"}, "ACEScg");
    write_map(dir / "skin_roughness.exr", maps.width, maps.height, metallic_roughness, {"R", "G", "B"}, "Raw");
    // The lashes: colour and strand coverage in one RGBA map over their tile (periodic wrap
    // reads tile 6's s as the image's), the glTF's alphaMode MASK.
    const LashMap lashes = paint_lash_map(head.character, default_skin_map_rules(), data_path("looks/materials.json"));
    write_map(dir / "lashes.exr", lashes.width, lashes.height, lashes.rgba, {"R", "G", "B", "A"}, "ACEScg");
    Character character = head.character;
    character.material_textures.assign(character.materials.size(), MaterialTextures{});
    for (std::size_t m = 0; m < character.materials.size(); ++m)
      if (character.materials[m] == "skin" || character.materials[m] == "lips") {
        MaterialTextures& t = character.material_textures[m];
        t.base_color.file = dir / "skin_albedo.exr";
        t.metallic_roughness.file = dir / "skin_roughness.exr";
        t.base_color.scale = t.metallic_roughness.scale = maps.scale();
      } else if (character.materials[m] == "lashes") {
        MaterialTextures& t = character.material_textures[m];
        t.base_color.file = dir / "lashes.exr";
        t.alpha_cutoff = lashes.alpha_cutoff;
      }
    save_character(character, argv[3], argv[4]);
    std::fprintf(stderr, "mien_ictbuild: %zu vertices, %zu triangles, %zu keypoints", head.character.positions.size(),
                 head.character.triangles.size(), head.character.keypoints.size());
    for (const auto& name : skipped) std::fprintf(stderr, "; keypoint %s shares a vertex, left out", name.c_str());
    std::fprintf(stderr, "\n");
    return 0;
  } catch (const mien::InputError& e) {
    std::fprintf(stderr, "mien_ictbuild: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mien_ictbuild: %s\n", e.what());
    return 1;
  }
}
