#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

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

// Skin, lips, gums, tongue and teeth scatter under the surface; skin and lips have two GGX lobes;
// the eyes stay opaque. A partial mean free path is raised to the floor in every channel.
TEST(Materials, DefaultLookScattersInSkinAndMouth) {
  const auto lib = MaterialLibrary::load(MaterialLibrary::default_path());
  for (const char* n : {"skin", "lips", "gums", "tongue", "teeth"}) {
    const Material& m = lib.find(n);
    EXPECT_TRUE(m.has_subsurface()) << n;
    EXPECT_GT(m.mean_free_path_mm.x, m.mean_free_path_mm.z) << n;  // red travels farthest
  }
  for (const char* n : {"skin", "lips"}) EXPECT_GT(lib.find(n).specular_lobe_2_weight, 0.0f) << n;
  for (const char* n : {"sclera", "iris"}) EXPECT_FALSE(lib.find(n).has_subsurface()) << n;
  // The teeth's walks leave only through the teeth (the gums run through their roots).
  EXPECT_TRUE(lib.find("teeth").subsurface_own_surface);
  EXPECT_FALSE(lib.find("skin").subsurface_own_surface);
  MaterialLibrary own;
  Material partial;
  partial.name = "partial";
  partial.mean_free_path_mm = Imath::V3f(2.0f, 0.0f, -1.0f);
  own.add(partial);
  EXPECT_EQ(own.find("partial").mean_free_path_mm, Imath::V3f(2.0f, 1e-3f, 1e-3f));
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
  EXPECT_GT(w.rect_lights()[0].area(), 0.0f);
}

// The portrait camera frames the 16:9 presets as the earlier 30-degree vertical field of view
// did; without a focus distance in the file it focuses on the nearest of the points it is
// given (a character's eyes), else on look_at; a file's focus distance scales with the subject.
TEST(SceneDescription, PortraitLensFramesAndFocuses) {
  const auto s = SceneDescription::load(SceneDescription::default_path());
  const Imath::V2f t = s.lens.tan_half_fov(1920, 1080);
  EXPECT_NEAR(std::atan(t.y) * 360.0f / 3.14159265f, 30.0f, 0.05f);
  EXPECT_GT(s.lens.f_stop, 0.0f);
  const Imath::Box3f b({-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f});
  const auto w = s.fitted_to_subject(b);
  const float to_target = (w.camera_look_at - w.camera_position).length();
  EXPECT_NEAR(w.camera().lens().focus_distance, to_target, 1e-5f);
  const Imath::V3f eyes[] = {{0.3f, 0.2f, 0.5f}, {-0.3f, 0.2f, 0.6f}, {0.0f, 0.0f, 100.0f}};  // the last behind the camera
  const Camera focused = w.focused_on(eyes).camera();
  EXPECT_NEAR(focused.lens().focus_distance, focused.depth_of(eyes[1]), 1e-5f);
  EXPECT_LT(focused.depth_of(eyes[1]), focused.depth_of(eyes[0]));
  SceneDescription given = s;
  given.focus_distance = 2.0f;
  const auto given_world = given.fitted_to_subject(b).focused_on(eyes);
  EXPECT_NEAR(given_world.camera().lens().focus_distance, 2.0f * std::sqrt(3.0f), 1e-5f);
}

// Degenerate camera or light descriptions are rejected with the file's name instead of turning
// into NaN rays.
TEST(SceneDescription, DegenerateCameraOrLightNamesFile) {
  const auto dir = std::filesystem::temp_directory_path() / "mien_render_test_scene";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string camera_ok =
      R"("camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y_degrees": 30})";
  const std::string light_ok =
      R"("area_light": {"center": [1, 1, 2], "look_at": [0, 0, 0], "size": [1, 1], "radiance": [5, 5, 5]})";
  // The camera at (0, 0, 3) on the origin with `fields` added, and the light above.
  const auto camera_with = [&](const std::string& fields) {
    return R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], )" + fields + "}, " + light_ok + "}";
  };
  const struct {
    const char* name;
    std::string json;
    const char* message;
  } cases[] = {
      {"ok", "{" + camera_ok + "," + light_ok + "}", nullptr},
      {"cam_at_target",
       R"({"camera": {"position": [0, 0, 0], "look_at": [0, 0, 0]},)" + light_ok + "}",
       "camera.position"},
      {"up_parallel",
       R"({"camera": {"position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 1, 0]},)" +
           light_ok + "}",
       "camera.up"},
      {"light_at_target",
       "{" + camera_ok +
           R"(, "area_light": {"center": [0, 0, 0], "look_at": [0, 0, 0], "size": [1, 1], "radiance": [5, 5, 5]}})",
       "area_light.center"},
      {"zero_size",
       "{" + camera_ok +
           R"(, "area_light": {"center": [1, 1, 2], "look_at": [0, 0, 0], "size": [0, 1], "radiance": [5, 5, 5]}})",
       "area_light.size"},
      {"negative_radiance",
       "{" + camera_ok +
           R"(, "area_light": {"center": [1, 1, 2], "look_at": [0, 0, 0], "size": [1, 1], "radiance": [5, -1, 5]}})",
       "area_light.radiance"},
      {"rig_ok",
       "{" + camera_ok +
           R"(, "area_lights": [{"center": [1, 1, 2], "look_at": [0, 0, 0], "size": [1, 1], "radiance": [5, 5, 5]},
                                {"center": [-1, 0, 2], "look_at": [0, 0, 0], "size": [2, 1], "radiance": [1, 1, 1]}]})",
       nullptr},
      {"rig_second_light_flat",
       "{" + camera_ok +
           R"(, "area_lights": [{"center": [1, 1, 2], "look_at": [0, 0, 0], "size": [1, 1], "radiance": [5, 5, 5]},
                                {"center": [-1, 0, 2], "look_at": [0, 0, 0], "size": [2, 0], "radiance": [1, 1, 1]}]})",
       "area_lights[1].size"},
      {"rig_empty", "{" + camera_ok + R"(, "area_lights": []})", "area_lights"},
      {"lens_ok",
       camera_with(R"("focal_length_mm": 85, "film_back_mm": [36, 24],
           "film_fit": "horizontal", "f_stop": 2.8, "focus_distance": 2.5)"),
       nullptr},
      {"lens_and_fov",
       camera_with(R"("focal_length_mm": 85, "fov_y_degrees": 30)"),
       "not both"},
      {"focal_zero",
       camera_with(R"("focal_length_mm": 0)"),
       "camera.focal_length_mm"},
      {"film_back_flat",
       camera_with(R"("focal_length_mm": 50, "film_back_mm": [36, 0])"),
       "camera.film_back_mm"},
      {"film_fit_unknown",
       camera_with(R"("focal_length_mm": 50, "film_fit": "overscan")"),
       "camera.film_fit"},
      {"f_stop_tiny",
       camera_with(R"("f_stop": 0.1)"),
       "camera.f_stop"},
      {"shutter_ok",
       camera_with(R"("shutter_degrees": 0, "pixel_filter_width": 1.5)"),
       nullptr},
      {"shutter_past_a_frame",
       camera_with(R"("shutter_degrees": 400)"),
       "camera.shutter_degrees"},
      {"shutter_negative",
       camera_with(R"("shutter_degrees": -10)"),
       "camera.shutter_degrees"},
      {"pixel_filter_too_narrow",
       camera_with(R"("pixel_filter_width": 0.5)"),
       "camera.pixel_filter_width"},
      {"focus_behind",
       camera_with(R"("focus_distance": -1)"),
       "camera.focus_distance"},
      {"fov_too_wide",
       camera_with(R"("fov_y_degrees": 175)"),
       "camera.fov_y_degrees"},
      // A field of the wrong type or a missing one: nlohmann's error carries its data path.
      {"fov_is_text",
       camera_with(R"("fov_y_degrees": "wide")"),
       "/camera/fov_y_degrees"},
      {"rig_second_light_radiance_text",
       "{" + camera_ok +
           R"(, "area_lights": [{"center": [1, 1, 2], "look_at": [0, 0, 0], "size": [1, 1], "radiance": [5, 5, 5]},
                                {"center": [-1, 0, 2], "look_at": [0, 0, 0], "size": [2, 1], "radiance": [1, "x", 1]}]})",
       "/area_lights/1/radiance/1"},
  };
  for (const auto& c : cases) {
    const auto file = dir / (std::string(c.name) + ".scene.json");
    std::ofstream(file) << c.json;
    if (!c.message) {
      EXPECT_NO_THROW(SceneDescription::load(file)) << c.name;
      continue;
    }
    try {
      SceneDescription::load(file);
      ADD_FAILURE() << c.name << ": expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
    }
  }
  try {
    SceneDescription::load(dir / "missing.scene.json");
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.scene.json"), std::string::npos) << e.what();
  }
}

TEST(Materials, MalformedFileNamesFile) {
  const auto dir = std::filesystem::temp_directory_path() / "mien_render_test_materials";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = dir / "broken.json";
  std::ofstream(file) << R"({"materials": {"skin": {"roughness": 0.5}}})";  // no base_color
  try {
    MaterialLibrary::load(file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(MaterialLibrary::load(dir / "missing.json"), std::runtime_error);
}

TEST(Materials, LambertianIsReadAndOffByDefault) {
  const auto dir = std::filesystem::temp_directory_path() / "mien_render_test_materials_lambertian";
  std::filesystem::create_directories(dir);
  const auto file = dir / "looks.json";
  std::ofstream(file) << R"({"materials": {"card": {"base_color": [0.18, 0.18, 0.18], "lambertian": true},
                                          "skin": {"base_color": [0.5, 0.3, 0.2]}}})";
  const auto lib = MaterialLibrary::load(file);
  EXPECT_TRUE(lib.find("card").lambertian);
  EXPECT_FALSE(lib.find("skin").lambertian);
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

namespace mien::render {
namespace {

// A sparse mask takes every level of the preset; a dense head stops when it has enough triangles.
TEST(Preset, SubdivisionStopsWhenTheMeshIsDenseEnough) {
  const RenderPreset preview = preset_by_name("preview"), film = preset_by_name("film");
  EXPECT_EQ(subdiv_level_for(preview, 898), 2);    // the MediaPipe mask: 14k triangles
  EXPECT_EQ(subdiv_level_for(preview, 47048), 1);  // the ICT-FaceKit head: 188k triangles
  EXPECT_EQ(subdiv_level_for(film, 898), 3);
  EXPECT_EQ(subdiv_level_for(film, 47048), 2);
  EXPECT_EQ(subdiv_level_for(preview, 200000), 0);
}

}  // namespace
}  // namespace mien::render
