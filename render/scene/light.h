#pragma once
// One-sided rectangular area light (emits on the side its normal faces) and the environment
// for rays that escape: a dim vertical gradient, reached by BSDF rays only, or an
// importance-sampled map (environment.h; radiance in ACEScg linear).
#include <Imath/ImathVec.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "render/scene/environment.h"

namespace mien::render {

struct RectLight {
  Imath::V3f corner{0.0f};  // one corner; the rectangle is corner + a*edge_u + b*edge_v
  Imath::V3f edge_u{1.0f, 0.0f, 0.0f};
  Imath::V3f edge_v{0.0f, 0.0f, 1.0f};
  Imath::V3f radiance{1.0f};  // emitted radiance, ACEScg linear

  Imath::V3f normal() const { return edge_u.cross(edge_v).normalized(); }
  float area() const { return edge_u.cross(edge_v).length(); }
  Imath::V3f point(float a, float b) const { return corner + edge_u * a + edge_v * b; }

  // Builds a w x h rectangle centred at `center`, facing `target`.
  static RectLight facing(const Imath::V3f& center, const Imath::V3f& target, float width,
                          float height, const Imath::V3f& radiance) {
    const Imath::V3f n = (target - center).normalized();
    Imath::V3f helper = std::abs(n.y) < 0.99f ? Imath::V3f(0, 1, 0) : Imath::V3f(1, 0, 0);
    const Imath::V3f u = helper.cross(n).normalized();  // u x v == n
    const Imath::V3f v = n.cross(u);
    RectLight l;
    l.edge_u = u * width;
    l.edge_v = v * height;
    l.corner = center - l.edge_u * 0.5f - l.edge_v * 0.5f;
    l.radiance = radiance;
    return l;
  }

  // Distance along a unit ray to the emitting side of the rectangle, if hit.
  std::optional<float> intersect(const Imath::V3f& o, const Imath::V3f& d) const {
    const Imath::V3f n = normal();
    const float denom = d.dot(n);
    if (denom >= 0.0f) return std::nullopt;  // back side or parallel: no emission
    const float t = (corner - o).dot(n) / denom;
    if (t <= 0.0f) return std::nullopt;
    const Imath::V3f rel = o + d * t - corner;
    const float a = rel.dot(edge_u) / edge_u.length2();
    const float b = rel.dot(edge_v) / edge_v.length2();
    if (a < 0.0f || a > 1.0f || b < 0.0f || b > 1.0f) return std::nullopt;
    return t;
  }
};

struct Environment {
  Imath::V3f top{0.02f};     // radiance looking straight up
  Imath::V3f bottom{0.005f}; // radiance looking straight down
  // When set, the environment is this map (the gradient is unused) and it is light-sampled.
  std::shared_ptr<const EnvironmentMap> map;
  const EnvironmentMap* sampled() const { return map.get(); }
  Imath::V3f radiance(const Imath::V3f& d) const {
    if (map) return map->radiance(d);
    const float t = std::clamp(0.5f * (d.y + 1.0f), 0.0f, 1.0f);
    return bottom * (1.0f - t) + top * t;
  }
};

}  // namespace mien::render
