#pragma once
// The Embree 3 scene: one triangle geometry over the refined topology, created once
// (RTC_BUILD_QUALITY_LOW, RTC_SCENE_FLAG_DYNAMIC: a fast rebuild every frame); per frame
// update() rewrites the vertex buffer and recommits. With two time steps it is a
// motion-blurred geometry (rtcSetGeometryTimeStepCount, one vertex buffer per step): the
// shutter's open at ray time 0 and its close at time 1, linear in between (docs/render.md,
// "Motion blur"). The renderer rebuilds (rather than
// refits): the BVH is then a function of the current frame's positions alone, and the
// benchmark (docs/BENCHMARKS.md) finds a refit no faster for a whole frame.
#include <embree3/rtcore.h>

#include <Imath/ImathVec.h>

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "render/subdiv/mesh.h"

namespace mien::render {

struct SurfaceHit {
  float t = 0.0f;         // distance along the unit ray
  unsigned prim_id = 0;   // refined triangle index
  float u = 0.0f, v = 0.0f;  // barycentrics: p = (1-u-v)*p0 + u*p1 + v*p2
  Imath::V3f geometric_normal{0.0f};  // Embree's Ng, normalised (orientation not relied on)
};

// How update() brings the BVH to the new positions: a fast rebuild (RTC_BUILD_QUALITY_LOW), or
// a refit of the first frame's tree (RTC_BUILD_QUALITY_REFIT: cheaper, but the tree degrades as
// the mesh moves away from that frame, and it depends on the frames rendered before).
enum class BvhUpdate { rebuild, refit };

class EmbreeScene {
 public:
  explicit EmbreeScene(const MeshTopology& topology, BvhUpdate update = BvhUpdate::rebuild);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Positions for topology.vertex_count vertices; rebuilds or refits the BVH. With `close`
  // (the shutter's close; `positions` are then its open) the geometry has two time steps until
  // an update without; a still frame has one, and its BVH is the one it had before motion blur.
  // Refitting supports still frames only.
  void update(std::span<const Imath::V3f> positions, std::span<const Imath::V3f> close = {});
  int time_steps() const { return static_cast<int>(vertices_.size()); }

  // through_shadow_transparent: the triangles set_shadow_transparent marks are not hit.
  // `time` in [0, 1] is the ray's moment between the shutter's open and close (ignored with
  // one time step).
  std::optional<SurfaceHit> intersect(const Imath::V3f& origin, const Imath::V3f& dir,
                                      float tnear, float tfar,
                                      bool through_shadow_transparent = false, float time = 0.0f) const;
  bool occluded(const Imath::V3f& origin, const Imath::V3f& dir, float tnear, float tfar,
                float time = 0.0f) const;
  // Triangles whose flag is non-zero never block occluded(), and intersect() passes them when
  // asked (Embree filters): the cornea lets the light sampled for the iris through, and the
  // path after its first scattering does not see it (docs/render.md, "Eyes"). One flag per
  // topology triangle; all zero (the default) installs no filter.
  void set_shadow_transparent(std::vector<unsigned char> per_triangle);
  // Cutouts (alpha-tested cards, the lashes): a hit on a triangle whose flag is non-zero is
  // kept only where solid_at(triangle, u, v) says so, for intersect() and occluded() alike.
  // solid_at must be thread-safe and a function of its arguments alone (so renders stay
  // deterministic). All flags zero removes the test.
  using SolidAt = std::function<bool(unsigned triangle, float u, float v)>;
  void set_cutout(std::vector<unsigned char> per_triangle, SolidAt solid_at);
  // The filters' user data: what each triangle lets through.
  struct Filters {
    std::vector<unsigned char> shadow_transparent, cutout;  // per triangle, empty: none
    SolidAt solid_at;
  };

 private:
  void build(const MeshTopology& topology, BvhUpdate update);
  void release();

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  RTCGeometry geometry_ = nullptr;
  std::vector<float*> vertices_;  // one buffer per time step, owned by Embree
  bool refit_ = false;
  int vertex_count_ = 0;
  std::size_t triangle_count_ = 0;
  bool refit_after_first_update_ = false;
  void install_filters();
  Filters filters_;
};

}  // namespace mien::render
