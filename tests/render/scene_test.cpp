#include <gtest/gtest.h>

#include <cmath>

#include "render/scene/embree_scene.h"
#include "render/scene/material.h"
#include "render/scene/preset.h"
#include "render/scene/scene_description.h"

namespace mien::render {
namespace {

MeshTopology one_triangle() {
  MeshTopology t;
  t.vertex_count = 3;
  t.triangles = {{0, 1, 2}};
  t.triangle_material = {0};
  t.material_names = {"skin"};
  return t;
}

TEST(EmbreeScene, HitsKnownTriangle) {
  EmbreeScene scene(one_triangle());
  const std::vector<Imath::V3f> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  scene.update(p);
  const auto hit = scene.intersect({0.25f, 0.25f, 2.0f}, {0, 0, -1}, 0.0f, 100.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 2.0f, 1e-6f);
  EXPECT_EQ(hit->prim_id, 0u);
  EXPECT_NEAR(hit->u, 0.25f, 1e-6f);
  EXPECT_NEAR(hit->v, 0.25f, 1e-6f);
  EXPECT_NEAR(std::abs(hit->geometric_normal.z), 1.0f, 1e-6f);
  EXPECT_FALSE(scene.intersect({0.8f, 0.8f, 2.0f}, {0, 0, -1}, 0.0f, 100.0f).has_value());
  EXPECT_FALSE(scene.intersect({0.25f, 0.25f, 2.0f}, {0, 0, -1}, 0.0f, 1.5f).has_value());
  EXPECT_TRUE(scene.occluded({0.25f, 0.25f, 2.0f}, {0, 0, -1}, 0.0f, 100.0f));
  EXPECT_FALSE(scene.occluded({0.25f, 0.25f, 2.0f}, {0, 0, 1}, 0.0f, 100.0f));
}

TEST(EmbreeScene, PerFrameUpdateMovesGeometry) {
  EmbreeScene scene(one_triangle());
  for (int frame = 0; frame < 3; ++frame) {
    const float z = static_cast<float>(frame);
    const std::vector<Imath::V3f> p = {{0, 0, z}, {1, 0, z}, {0, 1, z}};
    scene.update(p);
    const auto hit = scene.intersect({0.2f, 0.2f, 10.0f}, {0, 0, -1}, 0.0f, 100.0f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->t, 10.0f - z, 1e-5f);
  }
  const std::vector<Imath::V3f> wrong(2);
  EXPECT_THROW(scene.update(wrong), std::invalid_argument);
}

TEST(Materials, DefaultLookHasCharacterMaterials) {
  const auto lib = MaterialLibrary::load(MaterialLibrary::default_path());
  for (const char* n : {"skin", "sclera", "iris", "pupil", "teeth", "mouth"}) {
    const Material& m = lib.find(n);
    EXPECT_GT(m.base_color.x, 0.0f);
    EXPECT_LE(m.base_color.x, 1.0f);
    EXPECT_GT(m.roughness, 0.0f);
  }
}

TEST(Materials, UnknownNameNamesFileAndMaterial) {
  const auto lib = MaterialLibrary::load(MaterialLibrary::default_path());
  try {
    lib.find("eyebrow_glitter");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("looks/materials.json"), std::string::npos) << what;
    EXPECT_NE(what.find("eyebrow_glitter"), std::string::npos) << what;
  }
}

TEST(SceneDescription, PortraitLoadsAndFitsSubject) {
  const auto s = SceneDescription::load(SceneDescription::default_path());
  EXPECT_TRUE(s.subject_space);
  const Imath::Box3f b({8.0f, -2.0f, 0.0f}, {12.0f, 2.0f, 4.0f});  // centre (10,0,2)
  const auto w = s.fitted_to_subject(b);
  EXPECT_FALSE(w.subject_space);
  EXPECT_NEAR(w.camera_look_at.x, 10.0f, 1e-5f);
  EXPECT_NEAR(w.camera_look_at.z, 2.0f, 1e-5f);
  EXPECT_GT(w.camera_position.z, 2.0f + 3.0f);  // well in front of the subject
  EXPECT_GT(w.light().area(), 0.0f);
}

TEST(Presets, KnownAndUnknown) {
  const auto p = preset_by_name("preview");
  EXPECT_LE(p.width * p.height, 500 * 500);
  const auto f = preset_by_name("film");
  EXPECT_EQ(f.width, 1920);
  EXPECT_EQ(f.height, 1080);
  EXPECT_THROW(preset_by_name("ultra"), std::invalid_argument);
}

}  // namespace
}  // namespace mien::render
