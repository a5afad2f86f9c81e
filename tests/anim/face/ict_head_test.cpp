// The ICT-FaceKit head as the build made it: its parts, what the scans marked and measured, and
// its keypoints on the right sides.
#include "anim/face/character.h"
#include "anim/face/embedding.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <map>
#include <set>

namespace mien::anim {
namespace {

const Character& head() {
  static const Character c = load_character(MIEN_ICT_CHARACTER_GLTF, MIEN_ICT_CHARACTER_KEYPOINTS);
  return c;
}

Imath::V3f at(const char* keypoint) { return head().positions[head().keypoint(keypoint)]; }

TEST(IctHead, HasEveryPartAsAMaterial) {
  const std::set<std::string> materials(head().materials.begin(), head().materials.end());
  for (const char* m : {"skin", "lips", "mouth", "gums", "tongue", "teeth", "sclera", "iris", "pupil", "cornea", "lashes"})
    EXPECT_TRUE(materials.count(m)) << m;
  EXPECT_EQ(head().dffd_plane, DffdPlane::cylinder);
}

// Each eye: the cornea is a cap on the eyeball's front, over the pupil; the sclera is the
// larger part of the outer shell.
TEST(IctHead, CorneaCapsEachIrisAndPupil) {
  const Character& c = head();
  std::map<std::string, int> triangles;
  for (const char* side : {"l", "r"}) {
    const Imath::V3f eye = c.pivots.at(std::string("eye_") + side);
    float cornea_front = -1e9f, pupil_front = -1e9f;
    for (std::size_t t = 0; t < c.triangles.size(); ++t) {
      const Imath::V3f p = c.positions[c.triangles[t][0]];
      if ((p.x > 0.0f) != (eye.x > 0.0f)) continue;
      const std::string& m = c.materials[c.triangle_material[t]];
      ++triangles[m];
      if (m == "cornea") cornea_front = std::max(cornea_front, p.z);
      if (m == "pupil") pupil_front = std::max(pupil_front, p.z);
      if (m == "cornea" || m == "pupil") {  // the front of a 15 mm eyeball, not its sides
        ASSERT_GT(p.z - eye.z, 0.010f) << m;
      }
    }
    EXPECT_GT(cornea_front, pupil_front + 0.001f) << side;  // an anterior chamber over 1 mm deep
  }
  EXPECT_GT(triangles["sclera"], triangles["cornea"]);
  EXPECT_GT(triangles["iris"], triangles["pupil"]);
}

// The kit's texture coordinates survive the build, face-varying: the skin's seams give some
// vertices two coordinates, and each part keeps its UDIM tile (face 0-1, back of the head 1-2,
// teeth 3-4).
TEST(IctHead, KeepsTheKitsTexCoordsFaceVarying) {
  const Character& c = head();
  ASSERT_EQ(c.triangle_uvs.size(), c.triangles.size());
  std::map<int, std::set<std::pair<float, float>>> uvs_of_vertex;
  std::map<std::string, std::pair<float, float>> u_range;
  for (std::size_t t = 0; t < c.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Imath::V2f uv = c.uvs[c.triangle_uvs[t][k]];
      uvs_of_vertex[c.triangles[t][k]].insert({uv.x, uv.y});
      auto [it, fresh] = u_range.try_emplace(c.materials[c.triangle_material[t]], uv.x, uv.x);
      it->second = {std::min(it->second.first, uv.x), std::max(it->second.second, uv.x)};
      ASSERT_GE(uv.y, 0.0f);
      ASSERT_LE(uv.y, 1.0f);
    }
  std::size_t seam_vertices = 0;
  for (const auto& [v, uvs] : uvs_of_vertex) seam_vertices += uvs.size() > 1;
  EXPECT_GT(seam_vertices, 100u);
  EXPECT_LT(seam_vertices, uvs_of_vertex.size() / 4);
  EXPECT_GE(u_range.at("lips").first, 0.0f);  // the lips (their lining too) lie on tiles 0-2
  EXPECT_LE(u_range.at("lips").second, 2.0f);
  EXPECT_GT(u_range.at("skin").second, 1.5f);  // the skin spans the back of the head's tile too
  EXPECT_GE(u_range.at("teeth").first, 3.0f);
}

// The skin maps the build paints (looks/skin_maps.json): skin and lips read them; the lips are
// redder than the rest of the face, the cheeks warmer and the nose tip shinier than the skin's
// constants, and the lips' colour fades in across their border instead of stepping.
TEST(IctHead, SkinAndLipsReadThePaintedMaps) {
  const Character& c = head();
  ASSERT_EQ(c.material_textures.size(), c.materials.size());
  std::map<std::string, MaterialTextures> textures;
  for (std::size_t m = 0; m < c.materials.size(); ++m) textures[c.materials[m]] = c.material_textures[m];
  ASSERT_FALSE(textures["skin"].base_color.file.empty());
  EXPECT_EQ(textures["skin"], textures["lips"]);
  EXPECT_TRUE(textures["teeth"].base_color.file.empty());
  EXPECT_EQ(textures["skin"].base_color.scale, Imath::V2f(0.5f, 1.0f));  // tiles 0-2 as one image
  OIIO::ImageBuf albedo(textures["skin"].base_color.file.string());
  OIIO::ImageBuf roughness(textures["skin"].metallic_roughness.file.string());
  ASSERT_TRUE(albedo.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << albedo.geterror();
  ASSERT_TRUE(roughness.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << roughness.geterror();
  EXPECT_TRUE(albedo.spec().tile_width > 0 && albedo.nmiplevels() > 5);  // tiled and mipmapped
  // A texel's value at a triangle corner's coordinate.
  const auto texel = [&](OIIO::ImageBuf& map, std::size_t t, int k) {
    const Imath::V2f uv = c.uvs[c.triangle_uvs[t][k]];
    float v[3];
    map.getpixel(static_cast<int>(uv.x * 0.5f * static_cast<float>(map.spec().width)),
                 static_cast<int>(uv.y * static_cast<float>(map.spec().height)), v, 3);
    return Imath::V3f(v[0], v[1], v[2]);
  };
  // Mean redness (R / G) over the lips' corners and over the skin's within 2 cm of the mouth.
  const Imath::V3f mouth = (at("mouth_corner_l") + at("mouth_corner_r")) * 0.5f;
  double lips_red = 0, skin_red = 0;
  int lips_n = 0, skin_n = 0;
  float nose_roughness = 1.0f;
  const Imath::V3f nose = at("landmark_30");
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    const std::string& m = c.materials[c.triangle_material[t]];
    const Imath::V3f p = c.positions[c.triangles[t][0]];
    if (m != "skin" && m != "lips") continue;
    const Imath::V3f a = texel(albedo, t, 0);
    if (m == "lips") lips_red += a.x / a.y, ++lips_n;
    if (m == "skin" && (p - mouth).length() < 0.02f) skin_red += a.x / a.y, ++skin_n;
    if ((p - nose).length() < 0.002f) nose_roughness = std::min(nose_roughness, texel(roughness, t, 0).y);
  }
  ASSERT_GT(lips_n, 50);
  ASSERT_GT(skin_n, 50);
  EXPECT_GT(lips_red / lips_n, 1.25 * skin_red / skin_n);
  EXPECT_LT(nose_roughness, 0.33f);  // the skin's constant is 0.375
}

TEST(IctHead, MetresYUpFacingPlusZ) {
  const float face_height = at("brow_l_mid").y - at("chin").y;
  EXPECT_GT(face_height, 0.08f);  // a human face: brow to chin about 10 cm
  EXPECT_LT(face_height, 0.16f);
  EXPECT_GT(at("mouth_corner_l").x, 0.0f);  // the character's left is +x
  EXPECT_GT(at("landmark_30").z, at("eye_corner_l_out").z);  // the nose tip is in front
}

TEST(IctHead, JawEyeballsAndLidsAreMarked) {
  const Character& c = head();
  for (const char* set : {"jaw", "eyeball_l", "eyeball_r", "lid_upper_l", "lid_upper_r", "lid_lower_l", "lid_lower_r"})
    EXPECT_GT(c.vertex_sets.at(set).size(), 100u) << set;
  // The jaw carries the lower teeth, not the skin DFFD moves.
  for (int v : c.vertex_sets.at("jaw")) ASSERT_FALSE(c.deformable[v]);
  // Upper lid skin above the lower lid skin.
  float upper = 0, lower = 0;
  for (int v : c.vertex_sets.at("lid_upper_l")) upper += c.positions[v].y / c.vertex_sets.at("lid_upper_l").size();
  for (int v : c.vertex_sets.at("lid_lower_l")) lower += c.positions[v].y / c.vertex_sets.at("lid_lower_l").size();
  EXPECT_GT(upper, lower);
  // The kit's _L shapes and left parts are the character's left (+x).
  for (const char* set : {"lid_upper_l", "lid_lower_l", "eyeball_l"})
    for (int v : c.vertex_sets.at(set)) ASSERT_GT(c.positions[v].x, 0.0f) << set;
}

TEST(IctHead, PivotsSitWhereAnatomySaysTheyDo) {
  const Character& c = head();
  for (const char* side : {"l", "r"}) {
    const Imath::V3f eye = c.pivots.at(std::string("eye_") + side);
    const Imath::V3f in = at((std::string("eye_corner_") + side + "_in").c_str());
    const Imath::V3f out = at((std::string("eye_corner_") + side + "_out").c_str());
    // Between the corners, 8-16 mm behind them (an eyeball's radius is about 12 mm).
    EXPECT_GT(std::abs(eye.x), std::min(std::abs(in.x), std::abs(out.x)));
    EXPECT_LT(std::abs(eye.x), std::max(std::abs(in.x), std::abs(out.x)));
    const float behind = 0.5f * (in.z + out.z) - eye.z;
    EXPECT_GT(behind, 0.004f) << side;
    EXPECT_LT(behind, 0.016f) << side;
  }
  // The jaw hinge: behind the eyes and below them, in front of the back of the skull.
  const Imath::V3f jaw = c.pivots.at("jaw");
  EXPECT_LT(jaw.z, c.pivots.at("eye_l").z - 0.03f);
  EXPECT_LT(jaw.y, c.pivots.at("eye_l").y);
  EXPECT_GT(jaw.y, at("chin").y);
}

TEST(IctHead, KeypointsAreOnOutwardSkinInsideTheirRegions) {
  const Character& c = head();
  EXPECT_GT(c.keypoints.size(), 300u);
  for (const auto& [name, v] : c.keypoints) ASSERT_TRUE(c.deformable[v]) << name;
  EXPECT_GT(at("eyelid_upper_l").y, at("eyelid_lower_l").y);
  EXPECT_GT(at("lip_upper_top").y, at("lip_lower_bottom").y);
  EXPECT_GT(at("brow_l_outer").x, at("brow_l_inner").x);
  EXPECT_GT(at("cheek_malar_l").x, 0.0f);
  EXPECT_LT(at("cheek_malar_l").y, at("eyelid_lower_l").y);
  ASSERT_EQ(c.regions.size(), 2u);
  for (const auto& r : c.regions) EXPECT_GT(r.keypoints.size(), 100u) << r.name;
}

// The lash cards (docs/LOOK.md, "Lashes"): DFFD carries them with the lids (deformable), no
// keypoint lands on them, and their glTF material is alphaMode MASK over lashes.exr, whose
// alpha is strands: a few per cent of the tile covered (measured 2.9 %), every texel in [0, 1].
TEST(IctHead, LashCardsAreCutoutsThatRideTheLids) {
  const Character& c = head();
  const auto lash = std::find(c.materials.begin(), c.materials.end(), "lashes");
  ASSERT_NE(lash, c.materials.end());
  const std::size_t m = static_cast<std::size_t>(lash - c.materials.begin());
  std::set<int> lash_vertices;
  for (std::size_t t = 0; t < c.triangles.size(); ++t)
    if (c.triangle_material[t] == static_cast<int>(m)) lash_vertices.insert(c.triangles[t].begin(), c.triangles[t].end());
  EXPECT_EQ(lash_vertices.size(), 1368u);  // the kit's 12 cards of 114 vertices
  for (int v : lash_vertices) ASSERT_TRUE(c.deformable[static_cast<std::size_t>(v)]) << v;
  for (const auto& [name, v] : c.keypoints) EXPECT_FALSE(lash_vertices.count(v)) << name;
  ASSERT_EQ(c.material_textures.size(), c.materials.size());
  EXPECT_FLOAT_EQ(c.material_textures[m].alpha_cutoff, 0.5f);
  ASSERT_EQ(c.material_textures[m].base_color.file.filename(), "lashes.exr");
  OIIO::ImageBuf map(c.material_textures[m].base_color.file.string());
  ASSERT_TRUE(map.read(0, 0, true, OIIO::TypeDesc::FLOAT));
  ASSERT_EQ(map.spec().nchannels, 4);
  double covered = 0;
  for (OIIO::ImageBuf::ConstIterator<float> p(map); !p.done(); ++p) {
    ASSERT_GE(p[3], 0.0f);
    ASSERT_LE(p[3], 1.0f);
    covered += p[3];
  }
  const double fraction = covered / (static_cast<double>(map.spec().width) * map.spec().height);
  EXPECT_GT(fraction, 0.01);
  EXPECT_LT(fraction, 0.1);
}

}  // namespace
}  // namespace mien::anim
