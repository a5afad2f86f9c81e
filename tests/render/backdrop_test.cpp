// The seamless backdrop (render/scene/backdrop.h): its mesh follows the floor, the cove's
// quarter circle and the wall with the profile's exact normals; the scene file describes it in
// subject units; rendered, it is the background layer (no alpha, beauty, id layer or depth),
// and it takes the subject's shadow.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "base/input_error.h"
#include "render/scene/backdrop.h"
#include "test_util.h"

namespace mien::render {
namespace {

using Imath::V3f;

TEST(Backdrop, MeshFollowsTheFloorTheCoveAndTheWall) {
  Backdrop b;
  b.floor_y = -1.0f;
  b.wall_z = -2.0f;
  b.radius = 0.5f;
  b.top_y = 2.0f;
  b.front_z = 1.0f;
  b.width = 4.0f;
  b.cove_segments = 8;
  const BackdropMesh m = backdrop_mesh(b);
  ASSERT_EQ(m.positions.size(), 2u * (b.cove_segments + 3));
  ASSERT_EQ(m.triangles.size(), 2u * (b.cove_segments + 2));
  const V3f centre(0.0f, b.floor_y + b.radius, b.wall_z + b.radius);  // the cove's axis (x free)
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const V3f& p = m.positions[i];
    const V3f& n = m.normals[i];
    EXPECT_NEAR(n.length(), 1.0f, 1e-6f);
    EXPECT_NEAR(std::abs(p.x), 0.5f * b.width, 1e-6f);
    const bool floor = p.z >= centre.z - 1e-6f, wall = p.y >= centre.y - 1e-6f;
    if (floor) {
      EXPECT_NEAR(p.y, b.floor_y, 1e-6f);
      EXPECT_NEAR(n.y, 1.0f, 1e-6f);
    } else if (wall) {
      EXPECT_NEAR(p.z, b.wall_z, 1e-6f);
      EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    } else {  // in the cove: on the circle, its normal towards the axis
      const V3f to_axis(0.0f, centre.y - p.y, centre.z - p.z);
      EXPECT_NEAR(to_axis.length(), b.radius, 1e-5f);
      EXPECT_NEAR(to_axis.normalized().dot(n), 1.0f, 1e-5f);
    }
    EXPECT_GE(m.uvs[i].y, 0.0f);
    EXPECT_LE(m.uvs[i].y, 1.0f);
  }
  // Counter-clockwise seen from the front: each face's normal agrees with its corners'.
  for (const auto& t : m.triangles) {
    const V3f fn = (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    for (int k = 0; k < 3; ++k) EXPECT_GT(fn.dot(m.normals[t[k]]), 0.0f);
  }
}

TEST(Backdrop, SceneFileDescribesItInSubjectUnits) {
  const auto dir = testing::scratch_dir("backdrop_scene");
  const auto write = [&](const std::string& backdrop) {
    const auto file = dir / "scene.json";
    std::ofstream(file) << R"({"space": "subject", "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
      "area_light": {"center": [1, 1, 2], "look_at": [0, 0, 0], "size": [1, 1], "radiance": [5, 5, 5]},
      "backdrop": )" << backdrop << "}";
    return file;
  };
  const SceneDescription s = SceneDescription::load(write(R"({"floor_y": -1, "wall_z": -2, "radius": 0.5, "material": "paper"})"));
  ASSERT_TRUE(s.backdrop);
  EXPECT_EQ(s.backdrop->material, "paper");
  EXPECT_EQ(s.backdrop->top_y, Backdrop{}.top_y);  // the defaults for what is not given
  // A subject centred at (0, 1, 0) with half-diagonal 2.
  const SceneDescription w = s.fitted_to_subject(Imath::Box3f(V3f(-1.0f, 1.0f - std::sqrt(2.0f), -1.0f), V3f(1.0f, 1.0f + std::sqrt(2.0f), 1.0f)));
  EXPECT_NEAR(w.backdrop->floor_y, 1.0f - 2.0f, 1e-5f);
  EXPECT_NEAR(w.backdrop->wall_z, -4.0f, 1e-5f);
  EXPECT_NEAR(w.backdrop->radius, 1.0f, 1e-5f);
  EXPECT_NEAR(w.backdrop->width, 2.0f * Backdrop{}.width, 1e-5f);
  EXPECT_EQ(SceneDescription::load(write("{}")).backdrop->material, "backdrop");
  for (const char* bad : {R"({"radius": 0})", R"({"wall_z": 1, "front_z": 1.2, "radius": 0.5})", R"({"cove_segments": 0})",
                          R"({"width": -1})", R"({"material": ""})"})
    EXPECT_THROW(SceneDescription::load(write(bad)), InputError) << bad;
}

// A grey sphere before a backdrop lit from the camera's right: the wall right of the sphere is
// lit, the wall left of it lies in the sphere's shadow; both are background (alpha 0, no
// beauty, the largest depth), and the backdrop has no id layer.
TEST(Backdrop, RendersAsTheBackgroundAndTakesTheSubjectsShadow) {
  const auto mesh = icosphere(2);
  SceneDescription s = testing::sphere_scene();
  s.lens = Lens::vertical_fov(60.0f);
  s.lights[0].center = {3.0f, 0.0f, 4.0f};
  s.lights[0].look_at = {0.0f, 0.0f, 0.0f};
  s.lights[0].width = s.lights[0].height = 0.5f;
  s.lights[0].radiance = V3f(100.0f);  // about 0.09 off the lit wall
  s.environment.top = s.environment.bottom = V3f(0.0f);
  Backdrop b;
  b.floor_y = -1.5f;
  b.wall_z = -2.0f;
  b.radius = 0.5f;
  b.width = 10.0f;
  b.material = "paper";
  s.backdrop = b;
  MaterialLibrary looks = testing::grey_library();
  Material paper;
  paper.name = "paper";
  paper.base_color = V3f(0.5f);
  paper.lambertian = true;
  looks.add(paper);
  Renderer r(mesh.topology, looks, s, testing::tiny_preset(32, 32, 16, 0, 3));
  const FrameImage img = r.render(mesh.positions, 0);
  ASSERT_EQ(img.part_names, mesh.topology.material_names);
  // The wall at (+-2.2, 0, -2) lands on pixels 26 and 5 of row 16 (60 degrees over 32 pixels);
  // the sphere covers pixels 9-23.
  const auto at = [&](const std::vector<float>& layer, int x, int c = 1) { return layer[3 * (16 * 32 + x) + c]; };
  const float lit = at(img.background, 26), shadowed = at(img.background, 5);
  std::printf("wall: lit %.4f, in the shadow %.4f; sphere %.4f\n", lit, shadowed, at(img.beauty, 16));
  EXPECT_GT(lit, 0.05f);
  EXPECT_LT(shadowed, 0.2f * lit);
  for (int x : {5, 26}) {
    EXPECT_EQ(img.alpha[16 * 32 + x], 0.0f);
    EXPECT_EQ(at(img.beauty, x), 0.0f);
    EXPECT_EQ(img.depth[16 * 32 + x], kEmptyDepth);
  }
  EXPECT_EQ(img.alpha[16 * 32 + 16], 1.0f);
  EXPECT_GT(at(img.beauty, 20), 0.0f);
}

}  // namespace
}  // namespace mien::render
