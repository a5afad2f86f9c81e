#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "render/subdiv/subdivider.h"
#include "render/subdiv/procedural.h"

namespace mien::render {
namespace {

ProceduralMesh tetrahedron() {
  ProceduralMesh m;
  m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.topology.vertex_count = 4;
  m.topology.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  m.topology.triangle_material = {0, 1, 2, 3};
  m.topology.material_names = {"a", "b", "c", "d"};
  return m;
}

Imath::V3f face_normal(const std::vector<Imath::V3f>& p, const std::array<int, 3>& t) {
  return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).normalized();
}

// Largest angle (radians) between normals of triangles sharing an edge.
float max_dihedral(const MeshTopology& t, const std::vector<Imath::V3f>& p) {
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (std::size_t f = 0; f < t.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      edge_faces[std::minmax(t.triangles[f][k], t.triangles[f][(k + 1) % 3])].push_back(
          static_cast<int>(f));
  float worst = 0.0f;
  for (const auto& [e, fs] : edge_faces) {
    if (fs.size() != 2) continue;
    const float c = face_normal(p, t.triangles[fs[0]]).dot(face_normal(p, t.triangles[fs[1]]));
    worst = std::max(worst, std::acos(std::clamp(c, -1.0f, 1.0f)));
  }
  return worst;
}

TEST(Subdivider, FaceCountQuadruplesPerLevel) {
  const auto tet = tetrahedron();
  for (int level = 0; level <= 3; ++level) {
    Subdivider sub(tet.topology, level);
    EXPECT_EQ(sub.refined_topology().triangles.size(), 4u * (1u << (2 * level)));
    // Closed genus-0 triangle mesh: V - E + F = 2 with E = 3F/2.
    const int F = static_cast<int>(sub.refined_topology().triangles.size());
    EXPECT_EQ(sub.refined_topology().vertex_count - 3 * F / 2 + F, 2);
  }
}

TEST(Subdivider, StaysInsideConvexHullAndGetsSmoother) {
  const auto ico = icosphere(0);
  Subdivider sub(ico.topology, 2);
  std::vector<Imath::V3f> refined;
  sub.evaluate(ico.positions, refined);
  for (const auto& tri : ico.topology.triangles) {
    const Imath::V3f n = face_normal(ico.positions, tri);
    const float d = n.dot(ico.positions[tri[0]]);
    for (const auto& q : refined) EXPECT_LE(n.dot(q), d + 1e-5f);
  }
  const float before = max_dihedral(ico.topology, ico.positions);
  const float after = max_dihedral(sub.refined_topology(), refined);
  EXPECT_LT(after, 0.5f * before);
  // Loop on a regular icosahedron stays close to a sphere: all radii similar.
  float rmin = 1e9f, rmax = 0.0f;
  for (const auto& q : refined) {
    rmin = std::min(rmin, q.length());
    rmax = std::max(rmax, q.length());
  }
  EXPECT_GT(rmin / rmax, 0.95f);
}

TEST(Subdivider, ChildFacesInheritMaterial) {
  const auto tet = tetrahedron();
  Subdivider sub(tet.topology, 2);
  const auto& r = sub.refined_topology();
  ASSERT_EQ(r.triangle_material.size(), r.triangles.size());
  std::vector<int> per_material(4, 0);
  for (std::size_t f = 0; f < r.triangles.size(); ++f) {
    EXPECT_EQ(r.triangle_material[f], sub.control_face_of()[f]);  // material i on face i
    ++per_material[r.triangle_material[f]];
  }
  for (int c : per_material) EXPECT_EQ(c, 16);
  EXPECT_EQ(r.material_names, tet.topology.material_names);
}

TEST(Subdivider, PerFrameStencilsMatchReRefinement) {
  const auto ico = icosphere(1);
  Subdivider sub(ico.topology, 2);  // built once
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-0.2f, 0.2f);
  for (int frame = 0; frame < 3; ++frame) {
    std::vector<Imath::V3f> control = wobble(ico.positions, frame);
    for (auto& p : control) p += Imath::V3f(jitter(rng), jitter(rng), jitter(rng));
    std::vector<Imath::V3f> fast;
    sub.evaluate(control, fast);
    const auto reference = refine_positions_reference(ico.topology, 2, control);
    ASSERT_EQ(fast.size(), reference.size());
    for (std::size_t i = 0; i < fast.size(); ++i) EXPECT_LT((fast[i] - reference[i]).length(), 1e-5f);
  }
}

TEST(Subdivider, OpenMeshWithBoundaryRefines) {
  const auto plane = plane_xz(1.0f);
  Subdivider sub(plane.topology, 2);
  std::vector<Imath::V3f> refined;
  sub.evaluate(plane.positions, refined);
  EXPECT_EQ(sub.refined_topology().triangles.size(), 32u);
  for (const auto& q : refined) EXPECT_NEAR(q.y, 0.0f, 1e-6f);  // planar stays planar
}

TEST(Subdivider, SmoothNormalsAreUnitAndOutwardOnSphere) {
  const auto ico = icosphere(1);
  Subdivider sub(ico.topology, 1);
  RefinedFrame frame;
  sub.evaluate(ico.positions, frame);
  ASSERT_EQ(frame.normals.size(), frame.positions.size());
  for (std::size_t i = 0; i < frame.normals.size(); ++i) {
    EXPECT_NEAR(frame.normals[i].length(), 1.0f, 1e-5f);
    EXPECT_GT(frame.normals[i].dot(frame.positions[i].normalized()), 0.99f);
  }
}

// Quads subdivide with Catmull-Clark: a cube's six quads give 6 * 4^L quads (two triangles
// each); the stencils reproduce PrimvarRefiner's interpolation and limit projection; by the
// cube's symmetry the limit point at a face's centre has that face's axis as its normal.
TEST(Subdivider, QuadsSubdivideAsCatmullClarkToTheLimitSurface) {
  const auto cube = cube_quads();
  for (int level = 1; level <= 3; ++level) {
    Subdivider sub(cube.topology, level);
    EXPECT_EQ(sub.scheme(), Subdivider::Scheme::catmull_clark);
    EXPECT_EQ(sub.refined_topology().triangles.size(), 6u * (1u << (2 * level)) * 2u);
    RefinedFrame frame;
    sub.evaluate(cube.positions, frame);
    const auto reference = refine_positions_reference(cube.topology, level, cube.positions);
    ASSERT_EQ(frame.positions.size(), reference.size());
    for (std::size_t i = 0; i < reference.size(); ++i)
      EXPECT_LT((frame.positions[i] - reference[i]).length(), 1e-5f);
    int centres = 0;
    for (std::size_t i = 0; i < frame.positions.size(); ++i) {
      const Imath::V3f& p = frame.positions[i];
      EXPECT_GT(frame.normals[i].dot(p.normalized()), 0.5f);  // outward
      for (int axis = 0; axis < 3; ++axis) {
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        if (std::abs(p[a]) < 1e-6f && std::abs(p[b]) < 1e-6f) {
          ++centres;
          EXPECT_NEAR(std::abs(frame.normals[i][axis]), 1.0f, 1e-5f);
        }
      }
    }
    EXPECT_EQ(centres, 6);
    // The material of each refined triangle is its control quad's.
    for (int c : sub.control_face_of()) EXPECT_LT(c, 6);
  }
}

// A mixed mesh (one cube face as two triangles) is Catmull-Clark with its triangles, and stays
// close to the all-quad cube's limit surface away from that face.
TEST(Subdivider, MixedMeshIsCatmullClark) {
  auto mixed = cube_quads();
  mixed.topology.polygon_sizes = {3, 3, 4, 4, 4, 4, 4};
  Subdivider sub(mixed.topology, 2);
  EXPECT_EQ(sub.scheme(), Subdivider::Scheme::catmull_clark);
  // 2 triangles -> 3 quads each, 5 quads -> 4 each, then x4: (6 + 20) * 4 quads, two triangles each.
  EXPECT_EQ(sub.refined_topology().triangles.size(), (6u + 20u) * 4u * 2u);
  std::vector<Imath::V3f> out;
  sub.evaluate(mixed.positions, out);
  const auto reference = refine_positions_reference(mixed.topology, 2, mixed.positions);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_LT((out[i] - reference[i]).length(), 1e-5f);
}

// Texture coordinates without seams (one per vertex, (x, y) of the control point) are refined
// as the positions are: on a closed cube, every refined corner's coordinate is the (x, y) of its
// limit point, so the UVs are smooth across the control faces.
TEST(Subdivider, SeamlessTexCoordsFollowTheLimitSurface) {
  auto cube = cube_quads();
  for (const Imath::V3f& p : cube.positions) cube.topology.uvs.emplace_back(p.x, p.y);
  cube.topology.triangle_uvs = cube.topology.triangles;
  for (int level = 1; level <= 3; ++level) {
    Subdivider sub(cube.topology, level);
    const MeshTopology& refined = sub.refined_topology();
    ASSERT_EQ(refined.triangle_uvs.size(), refined.triangles.size());
    std::vector<Imath::V3f> limit;
    sub.evaluate(cube.positions, limit);
    for (std::size_t t = 0; t < refined.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Imath::V3f& p = limit[refined.triangles[t][k]];
        const Imath::V2f& uv = refined.uvs[refined.triangle_uvs[t][k]];
        ASSERT_NEAR(uv.x, p.x, 1e-5f) << level;
        ASSERT_NEAR(uv.y, p.y, 1e-5f) << level;
      }
  }
}

// A seam: each cube face its own UV island (the unit square moved to u = face). Face-varying
// coordinates stay on their own face's island at every refined corner (vertex-varying ones would
// average the islands at the shared vertices), and the islands' corners stay pinned.
TEST(Subdivider, TexCoordsKeepEachIslandAcrossASeam) {
  auto cube = cube_quads();
  MeshTopology& t = cube.topology;
  for (int face = 0; face < 6; ++face) {
    const int first = static_cast<int>(t.uvs.size());
    for (const Imath::V2f& corner : {Imath::V2f(0, 0), Imath::V2f(1, 0), Imath::V2f(1, 1), Imath::V2f(0, 1)})
      t.uvs.emplace_back(corner.x + 2.0f * static_cast<float>(face), corner.y);
    t.triangle_uvs.push_back({first, first + 1, first + 2});
    t.triangle_uvs.push_back({first, first + 2, first + 3});
  }
  Subdivider sub(t, 2);
  const MeshTopology& refined = sub.refined_topology();
  float lowest = 1.0f;
  for (std::size_t f = 0; f < refined.triangles.size(); ++f) {
    const float island = 2.0f * static_cast<float>(sub.control_face_of()[f]);
    for (int uv : refined.triangle_uvs[f]) {
      const Imath::V2f c = refined.uvs[uv];
      ASSERT_GE(c.x, island - 1e-6f);
      ASSERT_LE(c.x, island + 1.0f + 1e-6f);
      lowest = std::min(lowest, c.y);
    }
  }
  EXPECT_NEAR(lowest, 0.0f, 1e-6f);  // the pinned corners
  // A polygon whose corners' coordinates are not its triangles' fan is refused.
  t.triangle_uvs[1][0] = t.triangle_uvs[1][1];
  EXPECT_THROW(Subdivider(t, 1), std::invalid_argument);
}

TEST(Mesh, PolygonsMustBeTheirTrianglesFans) {
  auto cube = cube_quads();
  EXPECT_NO_THROW(validate(cube.topology));
  const PolygonList polygons = polygons_of(cube.topology);
  EXPECT_EQ(polygons.vertices, (std::vector<int>{0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 2, 3, 7, 6, 0, 4, 7, 3, 1, 2, 6, 5}));
  auto broken = cube;
  broken.topology.triangles[1] = {0, 3, 1};  // not the fan (0 1 2) (0 2 3) continues
  EXPECT_THROW(validate(broken.topology), std::invalid_argument);
  broken = cube;
  broken.topology.polygon_sizes.pop_back();  // the last two triangles belong to no polygon
  EXPECT_THROW(validate(broken.topology), std::invalid_argument);
  broken = cube;
  broken.topology.polygon_sizes[0] = 2;
  EXPECT_THROW(validate(broken.topology), std::invalid_argument);
}

// Embree stops on an assertion for rays beyond about 1.8e18; the camera follows the subject.
TEST(Mesh, PositionsTheRendererCannotTraceAreRefused) {
  std::vector<Imath::V3f> p = tetrahedron().positions;
  EXPECT_NO_THROW(validate_positions(p));
  p[3] = {kMaxCoordinate, -kMaxCoordinate, 0};
  EXPECT_NO_THROW(validate_positions(p));
  for (const Imath::V3f& bad : {Imath::V3f(1e20f, 0, 0), Imath::V3f(0, 0, -2e6f), Imath::V3f(0, std::nanf(""), 0)}) {
    p[2] = bad;
    try {
      validate_positions(p);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("vertex 2 at (", 0), 0u) << e.what();
    }
  }
}

TEST(Subdivider, RejectsBadInput) {
  auto tet = tetrahedron();
  EXPECT_THROW(Subdivider(tet.topology, 7), std::invalid_argument);
  Subdivider sub(tet.topology, 1);
  std::vector<Imath::V3f> out;
  std::vector<Imath::V3f> too_few(3);
  EXPECT_THROW(sub.evaluate(too_few, out), std::invalid_argument);
  tet.topology.triangles[0][1] = 9;
  EXPECT_THROW(Subdivider(tet.topology, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mien::render
