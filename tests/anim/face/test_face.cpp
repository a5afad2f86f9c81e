#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/input_error.h"
#include "anim/face/character.h"
#include "anim/face/default_character.h"
#include "anim/face/face_mesh_asset.h"

namespace fs = std::filesystem;
using namespace mien;
using namespace mien::anim;

namespace {

const Character& default_character() {
  static const Character c = load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS);
  return c;
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("mien_face_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                                  "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

bool has_edge(const Character& c, int a, int b) {
  for (const auto& t : c.triangles)
    for (int k = 0; k < 3; ++k)
      if ((t[k] == a && t[(k + 1) % 3] == b) || (t[k] == b && t[(k + 1) % 3] == a)) return true;
  return false;
}

// Expects load_character to throw an InputError naming `file` whose message contains `what`.
template <class F>
void expect_input_error(F&& f, const fs::path& file, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(FaceMeshAsset, ParsesCanonicalMesh) {
  const FaceMeshAsset a = read_face_mesh_asset(MIEN_FACE_MESH_DIR);
  EXPECT_EQ(a.positions.size(), 468u);
  EXPECT_EQ(a.triangles.size(), 898u);
  float lo = 1e9f, hi = -1e9f;
  for (const auto& p : a.positions) { lo = std::min(lo, p.x); hi = std::max(hi, p.x); }
  EXPECT_NEAR(hi - lo, 15.5f, 1.0f);  // centimetres
  // Nose tip (landmark 1) is the most forward point region: face looks towards +z.
  EXPECT_GT(a.positions[1].z, a.positions[33].z);
}

TEST(FaceMeshAsset, ByteRangeFromLoaderText) {
  const std::string js = R"(loadPackage({"files": [{"filename": "/a/x.tflite", "start": 0, "end": 10},
    {"filename": "/b/geometry_pipeline_metadata_landmarks.binarypb", "start": 10, "end": 42}]}))";
  const PackedRange r = find_packed_range(js, kFaceMeshMetadataFile);
  EXPECT_EQ(r.start, 10u);
  EXPECT_EQ(r.end, 42u);
  EXPECT_THROW(find_packed_range(js, "missing.binarypb"), InputError);
  const std::string huge = "\n{\"filename\": \"/b/geometry_pipeline_metadata_landmarks.binarypb\", \"start\": 1, "
                           "\"end\": 123456789012345678901234567890}";
  try {
    find_packed_range(huge, kFaceMeshMetadataFile, "huge.js");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "huge.js");
    EXPECT_EQ(e.line(), 2);
  }
}

TEST(FaceMeshAsset, PackedAndTruncatedProtobuf) {
  // Mesh3d with packed vertex_buffer (one vertex) and packed index_buffer (0,0,0).
  std::string mesh;
  mesh += '\x08'; mesh += '\x00';  // vertex_type 0
  mesh += '\x10'; mesh += '\x00';  // primitive_type 0
  mesh += '\x1a'; mesh += '\x14';  // field 3, 20 bytes
  mesh += std::string(20, '\0');
  mesh += '\x22'; mesh += '\x03'; mesh += std::string(3, '\0');  // field 4 packed
  std::string msg = "\x0a";
  msg += static_cast<char>(mesh.size());
  msg += mesh;
  const FaceMeshAsset a = parse_geometry_pipeline_metadata(msg);
  EXPECT_EQ(a.positions.size(), 1u);
  EXPECT_EQ(a.triangles.size(), 1u);
  EXPECT_THROW(parse_geometry_pipeline_metadata(msg.substr(0, msg.size() - 2)), InputError);
}

TEST(DefaultCharacter, LoadsAndHasAllParts) {
  const Character& c = default_character();
  EXPECT_GT(c.positions.size(), 468u);
  std::set<std::string> mats(c.materials.begin(), c.materials.end());
  for (const char* m : {"skin", "sclera", "iris", "pupil", "teeth", "mouth"}) EXPECT_TRUE(mats.count(m)) << m;
  for (int v = 0; v < 468; ++v) EXPECT_TRUE(c.deformable[v]);
  for (std::size_t v = 468; v < c.positions.size(); ++v) EXPECT_FALSE(c.deformable[v]);
  for (const auto& n : required_keypoint_names()) ASSERT_TRUE(c.keypoints.count(n)) << n;
  // Metres: about 15 cm wide.
  float lo = 1e9f, hi = -1e9f;
  for (int v = 0; v < 468; ++v) { lo = std::min(lo, c.positions[v].x); hi = std::max(hi, c.positions[v].x); }
  EXPECT_NEAR(hi - lo, 0.155f, 0.01f);
}

TEST(DefaultCharacter, NoDegenerateTrianglesAndEveryVertexUsed) {
  const Character& c = default_character();
  std::vector<bool> used(c.positions.size());
  for (const auto& t : c.triangles) {
    const auto n = (c.positions[t[1]] - c.positions[t[0]]).cross(c.positions[t[2]] - c.positions[t[0]]);
    EXPECT_GT(n.length(), 1e-10f);
    for (int v : t) used[v] = true;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
}

TEST(DefaultCharacter, PartsAreClosedMeshes) {
  const Character& c = default_character();
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    const auto& tr = c.triangles[t];
    if (c.deformable[tr[0]]) continue;
    for (int k = 0; k < 3; ++k) directed[{tr[k], tr[(k + 1) % 3]}]++;
  }
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u) << "open edge " << e.first << "-" << e.second;
  }
}

TEST(DefaultCharacter, MouthIsOpen) {
  const Character& c = default_character();
  std::set<int> upper(landmarks::kInnerLipUpper.begin(), landmarks::kInnerLipUpper.end());
  std::set<int> lower(landmarks::kInnerLipLower.begin(), landmarks::kInnerLipLower.end());
  upper.erase(78); upper.erase(308); lower.erase(78); lower.erase(308);
  for (int u : upper) EXPECT_FALSE(lower.count(u));
  for (const auto& t : c.triangles) {
    bool has_u = false, has_l = false;
    for (int v : t) { has_u |= upper.count(v) > 0; has_l |= lower.count(v) > 0; }
    EXPECT_FALSE(has_u && has_l) << t[0] << " " << t[1] << " " << t[2];
  }
  EXPECT_FALSE(has_edge(c, c.keypoint("lip_upper_low"), c.keypoint("lip_lower_top")));
  EXPECT_GT(c.positions[c.keypoint("lip_upper_low")].y, c.positions[c.keypoint("lip_lower_top")].y);
}

TEST(DefaultCharacter, EyeOpeningsHaveNoSkin) {
  const Character& c = default_character();
  for (const auto& loop : {std::vector<int>(landmarks::kEyeRight.begin(), landmarks::kEyeRight.end()),
                           std::vector<int>(landmarks::kEyeLeft.begin(), landmarks::kEyeLeft.end())}) {
    const std::set<int> on(loop.begin(), loop.end());
    for (std::size_t t = 0; t < c.triangles.size(); ++t) {
      const auto& tr = c.triangles[t];
      EXPECT_FALSE(on.count(tr[0]) && on.count(tr[1]) && on.count(tr[2])) << "triangle " << t << " closes an eye";
    }
    // Lids are separate: no edge joins the upper-lid midpoint to the lower-lid midpoint.
    EXPECT_FALSE(has_edge(c, loop[12], loop[4]));
  }
}

TEST(DefaultCharacter, PartsSitBehindTheSkin) {
  const Character& c = default_character();
  EXPECT_EQ(count_parts_in_front_of_skin(c), 0);
  // Eyeballs lie behind their eye openings, teeth behind the mouth.
  for (const char* side : {"l", "r"}) {
    const auto in = c.positions[c.keypoint(std::string("eye_corner_") + side + "_in")];
    const auto out = c.positions[c.keypoint(std::string("eye_corner_") + side + "_out")];
    const float cx = 0.5f * (in.x + out.x);
    bool sclera_near = false;
    for (std::size_t t = 0; t < c.triangles.size(); ++t)
      if (c.materials[c.triangle_material[t]] == "pupil" && std::abs(c.positions[c.triangles[t][0]].x - cx) < 0.003f)
        sclera_near = true;
    EXPECT_TRUE(sclera_near) << side;
  }
}

TEST(DefaultCharacter, KeypointsSides) {
  const Character& c = default_character();
  EXPECT_GT(c.positions[c.keypoint("mouth_corner_l")].x, 0);
  EXPECT_LT(c.positions[c.keypoint("mouth_corner_r")].x, 0);
  EXPECT_GT(c.positions[c.keypoint("eye_corner_l_out")].x, c.positions[c.keypoint("eye_corner_l_in")].x);
  EXPECT_LT(c.positions[c.keypoint("eye_corner_r_out")].x, c.positions[c.keypoint("eye_corner_r_in")].x);
  EXPECT_GT(c.positions[c.keypoint("brow_l_outer")].x, c.positions[c.keypoint("brow_l_inner")].x);
  EXPECT_GT(c.positions[c.keypoint("eyelid_upper_l")].y, c.positions[c.keypoint("eyelid_lower_l")].y);
  EXPECT_GT(c.positions[c.keypoint("lip_upper_top")].y, c.positions[c.keypoint("lip_upper_low")].y);
  EXPECT_GT(c.positions[c.keypoint("lip_lower_top")].y, c.positions[c.keypoint("lip_lower_bottom")].y);
  EXPECT_GT(c.positions[c.keypoint("lip_lower_bottom")].y, c.positions[c.keypoint("chin")].y);
  for (const auto& [n, v] : c.keypoints) {
    const bool left = n.find("_l_") != std::string::npos || n.ends_with("_l");
    const bool right = n.find("_r_") != std::string::npos || n.ends_with("_r");
    if (left) { EXPECT_GT(c.positions[v].x, 0) << n; }
    if (right) { EXPECT_LT(c.positions[v].x, 0) << n; }
  }
}

TEST(DefaultCharacter, RegionHullsContainKeypointsWithMargin) {
  const Character& c = default_character();
  ASSERT_EQ(c.regions.size(), 2u);
  std::set<std::string> covered;
  for (const auto& r : c.regions) {
    const auto hull = region_hull(c, r);
    ASSERT_GE(hull.size(), 3u);
    for (const auto& k : r.keypoints) {
      const auto& p = c.positions[c.keypoint(k)];
      EXPECT_GT(hull_inside_distance(hull, {p.x, p.y}), 0.003f) << r.name << " " << k;
      covered.insert(k);
    }
  }
  for (const auto& n : required_keypoint_names()) EXPECT_TRUE(covered.count(n)) << n;
}

TEST(DefaultCharacter, NeutralMeasures) {
  const NeutralMeasures m = neutral_measures(default_character());
  EXPECT_NEAR(m.H, 0.0536f, 0.002f);
  EXPECT_GT(m.eye_opening_l, 0.004f);
  EXPECT_NEAR(m.eye_opening_l, m.eye_opening_r, 1e-5f);
  EXPECT_NEAR(m.brow_width_l, m.brow_width_r, 1e-5f);
  EXPECT_GT(m.brow_width_l, 0.03f);
  EXPECT_GT(m.mouth_width, 0.045f);
}

TEST(CharacterIO, RoundTripIsIdentical) {
  const Character& a = default_character();
  const fs::path d = temp_dir();
  save_character(a, d / "x.gltf", d / "x.keypoints.json");
  const Character b = load_character(d / "x.gltf", d / "x.keypoints.json");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_material, b.triangle_material);
  EXPECT_EQ(a.materials, b.materials);
  EXPECT_EQ(a.keypoints, b.keypoints);
  EXPECT_EQ(a.deformable, b.deformable);
  EXPECT_EQ(a.polygon_sizes, b.polygon_sizes);
  EXPECT_EQ(a.source, b.source);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (std::size_t i = 0; i < a.regions.size(); ++i) {
    EXPECT_EQ(a.regions[i].name, b.regions[i].name);
    EXPECT_EQ(a.regions[i].keypoints, b.regions[i].keypoints);
    EXPECT_EQ(a.regions[i].auxiliary, b.regions[i].auxiliary);
  }
  fs::remove_all(d);
}

// The ICT head's face-varying texture coordinates survive the round trip (the file splits its
// seam vertices into copies that _MIEN_VERTEX welds back): the same vertices, and the same
// coordinate at every corner (the file indexes them by its own vertices); its maps too.
TEST(CharacterIO, TexCoordsAndMapsRoundTrip) {
  const Character a = load_character(MIEN_ICT_CHARACTER_GLTF, MIEN_ICT_CHARACTER_KEYPOINTS);
  const fs::path d = temp_dir();
  save_character(a, d / "x.gltf", d / "x.keypoints.json");
  const Character b = load_character(d / "x.gltf", d / "x.keypoints.json");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.keypoints, b.keypoints);
  ASSERT_FALSE(a.triangle_uvs.empty());
  ASSERT_EQ(a.triangle_uvs.size(), b.triangle_uvs.size());
  for (std::size_t t = 0; t < a.triangle_uvs.size(); ++t)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.uvs[a.triangle_uvs[t][k]], b.uvs[b.triangle_uvs[t][k]]) << t;
  EXPECT_FALSE(a.material_textures.empty());
  EXPECT_EQ(a.material_textures, b.material_textures);
  // The file has more glTF vertices than the head (the seams' copies).
  const nlohmann::json j = nlohmann::json::parse(slurp(d / "x.gltf"));
  EXPECT_GT(j["accessors"][0]["count"].get<std::size_t>(), a.positions.size());
  fs::remove_all(d);
}

// A character's polygons (the ICT head's quads) survive the glTF round trip as the primitives'
// mien_polygon_sizes; sizes whose triangles are not one polygon's fan are an input error.
TEST(CharacterIO, PolygonSizesRoundTrip) {
  Character a = default_character();
  const int v0 = static_cast<int>(a.positions.size());
  for (const Imath::V3f& p : {Imath::V3f(0, 0, -1), Imath::V3f(0.01f, 0, -1), Imath::V3f(0.01f, 0.01f, -1), Imath::V3f(0, 0.01f, -1)}) {
    a.positions.push_back(p);
    a.deformable.push_back(false);
  }
  a.polygon_sizes.assign(a.triangles.size(), 3);
  a.triangles.push_back({v0, v0 + 1, v0 + 2});
  a.triangles.push_back({v0, v0 + 2, v0 + 3});
  a.triangle_material.insert(a.triangle_material.end(), 2, 0);
  a.polygon_sizes.push_back(4);
  const fs::path d = temp_dir();
  save_character(a, d / "x.gltf", d / "x.keypoints.json");
  EXPECT_EQ(load_character(d / "x.gltf", d / "x.keypoints.json").polygon_sizes, a.polygon_sizes);
  a.triangles.back() = {v0, v0 + 3, v0 + 2};  // no longer the fan of (v0 v1 v2)
  save_character(a, d / "y.gltf", d / "y.keypoints.json");
  expect_input_error([&] { load_character(d / "y.gltf", d / "y.keypoints.json"); }, d / "y.gltf", "fan");
  fs::remove_all(d);
}

// A head's glTF metallic-roughness textures (as Blender writes them: images beside the file,
// KHR_texture_transform on the texture reference) reach the character; an image that is not
// there is an input error naming it.
TEST(CharacterIO, MaterialTexturesAreRead) {
  const fs::path d = temp_dir();
  Character a = load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS);
  a.uvs = {{0.25f, 0.5f}};
  a.triangle_uvs.assign(a.triangles.size(), {0, 0, 0});
  save_character(a, d / "x.gltf", d / "x.keypoints.json");
  nlohmann::json j = nlohmann::json::parse(slurp(d / "x.gltf"));
  j["images"] = {{{"uri", "albedo.png"}}, {{"uri", "maps/rough.png"}}};
  j["textures"] = {{{"source", 0}}, {{"source", 1}}};
  j["extensionsUsed"] = {"KHR_texture_transform"};
  auto& pbr = j["materials"][0]["pbrMetallicRoughness"];
  pbr["baseColorTexture"] = {{"index", 0},
                             {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0}}, {"scale", {0.5, 1}}}}}}};
  pbr["metallicRoughnessTexture"] = {{"index", 1}};
  write(d / "y.gltf", j.dump());
  fs::copy_file(d / "x.keypoints.json", d / "y.keypoints.json");
  expect_input_error([&] { load_character(d / "y.gltf", d / "y.keypoints.json"); }, d / "y.gltf", "albedo.png");
  write(d / "albedo.png", "not read by the loader");
  fs::create_directories(d / "maps");
  write(d / "maps" / "rough.png", "not read by the loader");
  const Character b = load_character(d / "y.gltf", d / "y.keypoints.json");
  ASSERT_EQ(b.material_textures.size(), b.materials.size());
  const MaterialTextures& t = b.material_textures[0];
  EXPECT_EQ(t.base_color.file, (d / "albedo.png").lexically_normal());
  EXPECT_EQ(t.base_color.offset, Imath::V2f(0.5f, 0.0f));
  EXPECT_EQ(t.base_color.scale, Imath::V2f(0.5f, 1.0f));
  EXPECT_EQ(t.metallic_roughness.file, (d / "maps" / "rough.png").lexically_normal());
  EXPECT_EQ(t.metallic_roughness.scale, Imath::V2f(1.0f));
  // Every corner reads the one coordinate written, through TEXCOORD_0.
  for (const auto& tri : b.triangle_uvs)
    for (int uv : tri) ASSERT_EQ(b.uvs[uv], Imath::V2f(0.25f, 0.5f));
  // Written back, the textures keep their files and transform.
  save_character(b, d / "z.gltf", d / "z.keypoints.json");
  EXPECT_EQ(load_character(d / "z.gltf", d / "z.keypoints.json").material_textures, b.material_textures);
  fs::remove_all(d);
}

class BadKeypoints : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = temp_dir();
    text = slurp(MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS);
    j = nlohmann::json::parse(text);
    kp = dir / "bad.keypoints.json";
  }
  void TearDown() override { fs::remove_all(dir); }
  void expect(const nlohmann::json& doc, const std::string& what) {
    write(kp, doc.dump(2));
    expect_input_error([&] { load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, kp); }, kp, what);
  }
  fs::path dir, kp;
  std::string text;
  nlohmann::json j;
};

TEST_F(BadKeypoints, MissingFile) {
  expect_input_error([&] { load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, dir / "none.json"); }, dir / "none.json", "does not exist");
  expect_input_error([&] { load_character(dir / "none.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS); }, dir / "none.gltf", "does not exist");
}

TEST_F(BadKeypoints, MalformedJsonGivesLine) {
  write(kp, "{\n  \"keypoints\": {\n    \"chin\": 175,,\n  }\n}\n");
  try {
    load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, kp);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kp.string());
    EXPECT_EQ(e.line(), 3);
  }
}

TEST_F(BadKeypoints, MissingKeypoint) {
  j["keypoints"].erase("chin");
  expect(j, "\"chin\"");
}

TEST_F(BadKeypoints, IndexOutOfRange) {
  j["keypoints"]["chin"] = 100000;
  expect(j, "keypoints.\"chin\"");
  j["keypoints"]["chin"] = -1;
  expect(j, "out of range");
  j["keypoints"]["chin"] = "x";
  expect(j, "integer");
}

TEST_F(BadKeypoints, DuplicateNameAndIndex) {
  std::string dup = text;
  const auto pos = dup.find("\"chin\"");
  dup.insert(pos, "\"chin\": 17,\n    ");
  write(kp, dup);
  expect_input_error([&] { load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, kp); }, kp, "duplicate field \"chin\"");
  j["keypoints"]["chin"] = j["keypoints"]["lip_lower_bottom"];
  expect(j, "duplicate");
}

TEST_F(BadKeypoints, RegionNamesUnknownKeypoint) {
  j["regions"][0]["keypoints"].push_back("nose_tip");
  expect(j, "\"nose_tip\"");
}

TEST_F(BadKeypoints, RegionHullMustContainKeypoints) {
  auto& aux = j["regions"][1]["auxiliary"];
  nlohmann::json few = nlohmann::json::array({aux[0], aux[1], aux[2]});
  aux = few;
  expect(j, "convex hull");
  j["regions"].erase(1);
  expect(j, "missing required region \"mouth\"");
}

TEST_F(BadKeypoints, KeypointOnFixedPart) {
  j["keypoints"]["chin"] = static_cast<int>(default_character().positions.size()) - 1;
  expect(j, "not a deformable");
}

TEST(BadGltf, MalformedAndNonTriangle) {
  const fs::path d = temp_dir();
  write(d / "bad.gltf", "{ not json");
  expect_input_error([&] { load_character(d / "bad.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS); }, d / "bad.gltf", "glTF");
  // Take the default glTF and switch its first primitive to LINES.
  auto g = nlohmann::json::parse(slurp(MIEN_MEDIAPIPE_CHARACTER_GLTF));
  g["meshes"][0]["primitives"][0]["mode"] = 1;
  write(d / "lines.gltf", g.dump());
  expect_input_error([&] { load_character(d / "lines.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS); }, d / "lines.gltf",
                     "meshes[0].primitives[0].mode");
  // An index past the vertex count: drop most of POSITION.
  g["meshes"][0]["primitives"][0]["mode"] = 4;
  g["accessors"][0]["count"] = 10;
  write(d / "short.gltf", g.dump());
  expect_input_error([&] { load_character(d / "short.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS); }, d / "short.gltf",
                     "out of range");
  fs::remove_all(d);
}

TEST(BadGltf, HugeCountsAndNonFiniteVerticesAreErrorsNotCrashes) {
  const fs::path d = temp_dir();
  const auto good = nlohmann::json::parse(slurp(MIEN_MEDIAPIPE_CHARACTER_GLTF));
  // 2^62 VEC3 floats: 12 * (count - 1) + 12 wraps to 0 in 64 bits.
  for (const std::uint64_t count : {std::uint64_t{1} << 62, (std::uint64_t{1} << 62) + 1}) {
    auto g = good;
    g["accessors"][0]["count"] = count;
    write(d / "huge.gltf", g.dump());
    expect_input_error([&] { load_character(d / "huge.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS); }, d / "huge.gltf",
                       "accessors[0]");
  }
  auto g = good;
  g["accessors"][0]["byteOffset"] = std::uint64_t{1} << 63;
  write(d / "offset.gltf", g.dump());
  expect_input_error([&] { load_character(d / "offset.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS); }, d / "offset.gltf",
                     "accessors[0]");
  g = good;
  g["nodes"][0]["scale"] = {1e300, 1e300, 1e300};
  write(d / "inf.gltf", g.dump());
  expect_input_error([&] { load_character(d / "inf.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS); }, d / "inf.gltf",
                     "not finite");
  fs::remove_all(d);
}

TEST(CharacterIO, WithoutScenesChildrenKeepTheirParentsTransform) {
  const fs::path d = temp_dir();
  auto g = nlohmann::json::parse(slurp(MIEN_MEDIAPIPE_CHARACTER_GLTF));
  g.erase("scenes");
  g.erase("scene");
  g["nodes"].push_back({{"name", "parent"}, {"translation", {0.0, 0.25, 0.0}}, {"children", {0}}});
  write(d / "noscene.gltf", g.dump());
  const Character c = load_character(d / "noscene.gltf", MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS);
  const Character& a = default_character();
  ASSERT_EQ(c.positions.size(), a.positions.size());  // the child is merged once, not twice
  for (std::size_t v = 0; v < a.positions.size(); v += 97) {
    EXPECT_FLOAT_EQ(c.positions[v].x, a.positions[v].x);
    EXPECT_NEAR(c.positions[v].y, a.positions[v].y + 0.25f, 1e-6f);
  }
  fs::remove_all(d);
}

namespace mien::anim {
namespace {

// The optional rig fields: each wrong one is an InputError naming it.
TEST_F(BadKeypoints, RigFieldsNameTheirErrors) {
  nlohmann::json bad = j;
  bad["dffd_plane"] = "sphere";
  expect(bad, "dffd_plane");
  bad = j;
  bad["vertex_sets"] = {{"jaws", {1, 2}}};
  expect(bad, "vertex_sets.\"jaws\"");
  bad = j;
  bad["vertex_sets"] = {{"jaw", {1, 100000}}};
  expect(bad, "vertex_sets.\"jaw\"");
  bad = j;
  bad["pivots"] = {{"jaw", {0.0, 1.0}}};
  expect(bad, "pivots.\"jaw\"");
  bad = j;
  bad["pivots"] = {{"nose", {0.0, 1.0, 2.0}}};
  expect(bad, "pivots.\"nose\"");
  bad = j;
  bad["follows"] = {{{"keypoint", "chin"}, {"follows", {"nose_tip"}}}};
  expect(bad, "follows");
}

TEST_F(BadKeypoints, RigFieldsRoundTrip) {
  j["dffd_plane"] = "cylinder";
  j["vertex_sets"] = {{"jaw", {1, 2, 3}}};
  j["pivots"] = {{"eye_l", {0.03, 0.04, 0.05}}};
  j["follows"] = {{{"keypoint", "lip_upper_top_l"}, {"follows", {"lip_upper_top", "mouth_corner_l"}}}};
  write(kp, j.dump(2));
  const Character c = load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, kp);
  EXPECT_EQ(c.dffd_plane, DffdPlane::cylinder);
  EXPECT_EQ(c.vertex_sets.at("jaw"), (std::vector<int>{1, 2, 3}));
  EXPECT_NEAR(c.pivots.at("eye_l").z, 0.05f, 1e-7f);
  ASSERT_EQ(c.follows.size(), 1u);
  EXPECT_EQ(c.follows[0].second, (std::vector<std::string>{"lip_upper_top", "mouth_corner_l"}));
}

// The dense keypoint numbering every per-frame stage shares: the paper's 37 at their enum's
// values, then the rig's own in name order, whatever order the rig gave them in.
TEST(KeypointIndex, PaperKeypointsFirstThenTheRigsOwnByName) {
  std::map<std::string, int> rig;
  for (std::size_t k = kKeypointCount; k-- > 0;) rig[std::string(kKeypointNames[k])] = static_cast<int>(k);
  rig["zz_cheek"] = 100;
  rig["aa_nose"] = 101;
  const KeypointIndex index(rig);
  ASSERT_EQ(index.size(), kKeypointCount + 2);
  for (std::size_t k = 0; k < kKeypointCount; ++k) {
    EXPECT_EQ(index.name(k), kKeypointNames[k]);
    EXPECT_EQ(index.of(kKeypointNames[k]), k);
  }
  EXPECT_EQ(index.of(Keypoint::brow_r_outer), kKeypointCount - 1);
  EXPECT_EQ(index.of("aa_nose"), kKeypointCount);
  EXPECT_EQ(index.of("zz_cheek"), kKeypointCount + 1);
  EXPECT_THROW(index.of("nose_tip"), std::out_of_range);
  rig.erase("chin");
  EXPECT_THROW(KeypointIndex{rig}, std::out_of_range);
}

TEST(KeypointOffsets, AddMarksMovedAndSumsOnlyWhatMoved) {
  KeypointOffsets a(kKeypointCount + 1), b(kKeypointCount + 1);
  a.add(Keypoint::chin, Imath::V3f(0, -1, 0));
  a.add(Keypoint::chin, Imath::V3f(0, -0.5f, 0));
  b.set(kKeypointCount, Imath::V3f(1, 0, 0));
  EXPECT_EQ(a[Keypoint::chin], Imath::V3f(0, -1.5f, 0));
  EXPECT_TRUE(a.moved(KeypointIndex::of(Keypoint::chin)));
  EXPECT_FALSE(a.moved(kKeypointCount));
  a += b;
  EXPECT_TRUE(a.moved(kKeypointCount));
  EXPECT_EQ(a[kKeypointCount], Imath::V3f(1, 0, 0));
  EXPECT_FALSE(a.moved(KeypointIndex::of(Keypoint::lip_upper_top)));
  EXPECT_EQ(a[Keypoint::lip_upper_top], Imath::V3f(0, 0, 0));
}

}  // namespace
}  // namespace mien::anim
