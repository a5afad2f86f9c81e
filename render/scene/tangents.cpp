#include "render/scene/tangents.h"

#include <algorithm>
#include <cmath>

namespace mien::render {

namespace {
// v without its component along the unit n, normalised; zero where nothing is left.
Imath::V3f in_plane(const Imath::V3f& v, const Imath::V3f& n) {
  const Imath::V3f p = v - n * n.dot(v);
  const float len = p.length();
  return len > 0.0f && std::isfinite(len) ? p / len : Imath::V3f(0.0f);
}

// The angle between the edges a and b leaving a corner.
float corner_angle(const Imath::V3f& a, const Imath::V3f& b) {
  const float la = a.length(), lb = b.length();
  if (!(la > 0.0f && lb > 0.0f)) return 0.0f;
  return std::acos(std::clamp(a.dot(b) / (la * lb), -1.0f, 1.0f));
}
}  // namespace

std::vector<Imath::V4f> vertex_tangents(const MeshTopology& topology, std::span<const Imath::V3f> positions,
                                        std::span<const Imath::V3f> normals) {
  const std::size_t n_uv = topology.uvs.size();
  std::vector<Imath::V3f> tangent(n_uv, Imath::V3f(0.0f)), bitangent(n_uv, Imath::V3f(0.0f));
  std::vector<int> vertex(n_uv, -1);
  for (std::size_t t = 0; t < topology.triangle_uvs.size(); ++t) {
    const auto& tri = topology.triangles[t];
    const auto& uv = topology.triangle_uvs[t];
    const Imath::V3f e1 = positions[tri[1]] - positions[tri[0]], e2 = positions[tri[2]] - positions[tri[0]];
    const Imath::V2f d1 = topology.uvs[uv[1]] - topology.uvs[uv[0]], d2 = topology.uvs[uv[2]] - topology.uvs[uv[0]];
    const float det = d1.x * d2.y - d2.x * d1.y;
    for (int k = 0; k < 3; ++k) vertex[uv[k]] = tri[k];
    if (!(std::abs(det) > 0.0f)) continue;  // no (s, t) mapping across this triangle
    // p = p0 + (s, t) solved for dP/ds and dP/dt; the bitangent points towards -t.
    const Imath::V3f dpds = (e1 * d2.y - e2 * d1.y) / det;
    const Imath::V3f up = -(e2 * d1.x - e1 * d2.x) / det;
    for (int k = 0; k < 3; ++k) {
      const Imath::V3f& p = positions[tri[k]];
      const float angle = corner_angle(positions[tri[(k + 1) % 3]] - p, positions[tri[(k + 2) % 3]] - p);
      const Imath::V3f& n = normals[tri[k]];
      tangent[uv[k]] += in_plane(dpds, n) * angle;
      bitangent[uv[k]] += in_plane(up, n) * angle;
    }
  }
  std::vector<Imath::V4f> out(n_uv);
  for (std::size_t i = 0; i < n_uv; ++i) {
    const Imath::V3f n = vertex[i] >= 0 ? normals[vertex[i]] : Imath::V3f(0.0f, 0.0f, 1.0f);
    Imath::V3f t = in_plane(tangent[i], n);
    if (t.length2() == 0.0f) t = in_plane(std::abs(n.x) < 0.9f ? Imath::V3f(1.0f, 0.0f, 0.0f) : Imath::V3f(0.0f, 1.0f, 0.0f), n);
    const float w = n.cross(t).dot(bitangent[i]) < 0.0f ? -1.0f : 1.0f;
    out[i] = Imath::V4f(t.x, t.y, t.z, w);
  }
  return out;
}

}  // namespace mien::render
