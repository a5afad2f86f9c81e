#pragma once
// The Embree 3 scene: one triangle geometry over the refined topology, created once
// (RTC_BUILD_QUALITY_LOW, RTC_SCENE_FLAG_DYNAMIC: a fast rebuild every frame); per frame
// update() rewrites the vertex buffer and recommits. A rebuild (rather than REFIT) keeps the
// BVH a function of the current frame's positions alone.
#include <embree3/rtcore.h>

#include <Imath/ImathVec.h>

#include <optional>
#include <span>

#include "render/subdiv/mesh.h"

namespace mien::render {

struct SurfaceHit {
  float t = 0.0f;         // distance along the unit ray
  unsigned prim_id = 0;   // refined triangle index
  float u = 0.0f, v = 0.0f;  // barycentrics: p = (1-u-v)*p0 + u*p1 + v*p2
  Imath::V3f geometric_normal{0.0f};  // Embree's Ng, normalised (orientation not relied on)
};

class EmbreeScene {
 public:
  explicit EmbreeScene(const MeshTopology& topology);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Positions for topology.vertex_count vertices; rebuilds the BVH.
  void update(std::span<const Imath::V3f> positions);

  std::optional<SurfaceHit> intersect(const Imath::V3f& origin, const Imath::V3f& dir,
                                      float tnear, float tfar) const;
  bool occluded(const Imath::V3f& origin, const Imath::V3f& dir, float tnear, float tfar) const;

 private:
  void build(const MeshTopology& topology);
  void release();

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  RTCGeometry geometry_ = nullptr;
  float* vertices_ = nullptr;  // owned by Embree
  int vertex_count_ = 0;
};

}  // namespace mien::render
