#include "render/scene/backdrop.h"

#include <cmath>
#include <numbers>

namespace mien::render {

BackdropMesh backdrop_mesh(const Backdrop& b) {
  // The profile in (y, z) from the floor's front edge to the wall's top, with its normals.
  struct Point {
    float y, z, ny, nz;
  };
  std::vector<Point> profile;
  profile.push_back({b.floor_y, b.front_z, 1.0f, 0.0f});
  // The cove: the circle about (floor_y + radius, wall_z + radius), from the floor's tangent
  // point (phi 0, normal +y) to the wall's (phi pi/2, normal +z); its normals point to the centre.
  for (int i = 0; i <= b.cove_segments; ++i) {
    const float phi = 0.5f * std::numbers::pi_v<float> * static_cast<float>(i) / static_cast<float>(b.cove_segments);
    const float c = std::cos(phi), s = std::sin(phi);
    profile.push_back({b.floor_y + b.radius * (1.0f - c), b.wall_z + b.radius * (1.0f - s), c, s});
  }
  profile.push_back({b.top_y, b.wall_z, 0.0f, 1.0f});
  std::vector<float> length(profile.size(), 0.0f);  // arc length from the front edge
  for (std::size_t i = 1; i < profile.size(); ++i)
    length[i] = length[i - 1] + std::hypot(profile[i].y - profile[i - 1].y, profile[i].z - profile[i - 1].z);
  BackdropMesh m;
  m.material = b.material;
  const float x[2] = {b.center_x - 0.5f * b.width, b.center_x + 0.5f * b.width};
  for (std::size_t i = 0; i < profile.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      m.positions.emplace_back(x[j], profile[i].y, profile[i].z);
      m.normals.emplace_back(0.0f, profile[i].ny, profile[i].nz);
      m.uvs.emplace_back(static_cast<float>(j), 1.0f - length[i] / length.back());
    }
  for (int i = 0; i + 1 < static_cast<int>(profile.size()); ++i) {
    const int v00 = 2 * i, v01 = 2 * i + 1, v10 = 2 * i + 2, v11 = 2 * i + 3;
    m.triangles.push_back({v00, v01, v11});
    m.triangles.push_back({v00, v11, v10});
  }
  return m;
}

}  // namespace mien::render

namespace mien::render {

MeshTopology with_backdrop(const MeshTopology& subject, const BackdropMesh& backdrop) {
  MeshTopology t = subject;
  const int material = static_cast<int>(t.material_names.size());
  t.material_names.push_back(backdrop.material);
  const int base = t.vertex_count, uv_base = static_cast<int>(t.uvs.size());
  const bool uvs = !t.triangle_uvs.empty();
  for (const auto& tri : backdrop.triangles) {
    t.triangles.push_back({base + tri[0], base + tri[1], base + tri[2]});
    t.triangle_material.push_back(material);
    if (uvs) t.triangle_uvs.push_back({uv_base + tri[0], uv_base + tri[1], uv_base + tri[2]});
  }
  if (uvs) t.uvs.insert(t.uvs.end(), backdrop.uvs.begin(), backdrop.uvs.end());
  t.vertex_count += static_cast<int>(backdrop.positions.size());
  // The refined topology's polygons are its triangles; the backdrop's are too.
  if (!t.polygon_sizes.empty()) t.polygon_sizes.insert(t.polygon_sizes.end(), backdrop.triangles.size(), 3);
  return t;
}

}  // namespace mien::render
