#include "render/scene/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mien::render {

namespace {
void check(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree error ") + std::to_string(static_cast<int>(err)) +
                             " in " + what);
}

// Embree's context with what a query lets through (Embree hands the filter the context it was
// given; the standard way to pass per-query data).
struct QueryContext {
  RTCIntersectContext embree;
  bool through_shadow_transparent = false;
};

float* new_vertex_buffer(RTCGeometry geometry, unsigned slot, int vertex_count) {
  return static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, slot, RTC_FORMAT_FLOAT3,
                                                     3 * sizeof(float), static_cast<std::size_t>(vertex_count)));
}

// The filter of both queries: a hit on a shadow-transparent triangle is not a hit when the
// query passes through them; a hit on a cutout triangle is not one where the cutout is a hole.
void filter_hits(const RTCFilterFunctionNArguments* args) {
  const bool through = reinterpret_cast<const QueryContext*>(args->context)->through_shadow_transparent;
  const auto& f = *static_cast<const EmbreeScene::Filters*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (through && !f.shadow_transparent.empty() && f.shadow_transparent[prim]) args->valid[i] = 0;
    else if (!f.cutout.empty() && f.cutout[prim] &&
             !f.solid_at(prim, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)))
      args->valid[i] = 0;
  }
}
}  // namespace

EmbreeScene::EmbreeScene(const MeshTopology& topology, BvhUpdate update) : vertex_count_(topology.vertex_count), triangle_count_(topology.triangles.size()) {
  validate(topology);
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
  try {
    build(topology, update);
  } catch (...) {
    release();  // the destructor does not run for a throwing constructor
    throw;
  }
}

void EmbreeScene::build(const MeshTopology& topology, BvhUpdate update) {
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_LOW);
  geometry_ = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry_, RTC_BUILD_QUALITY_LOW);
  refit_after_first_update_ = update == BvhUpdate::refit;
  refit_ = refit_after_first_update_;
  vertices_.push_back(new_vertex_buffer(geometry_, 0, vertex_count_));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry_, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             topology.triangles.size()));
  check(device_, "buffer allocation");
  for (std::size_t f = 0; f < topology.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) idx[3 * f + k] = static_cast<unsigned>(topology.triangles[f][k]);
  for (float* buffer : vertices_) std::fill(buffer, buffer + 3 * vertex_count_, 0.0f);
  rtcCommitGeometry(geometry_);
  rtcAttachGeometryByID(scene_, geometry_, 0);
  rtcCommitScene(scene_);
  check(device_, "initial commit");
}

EmbreeScene::~EmbreeScene() { release(); }

void EmbreeScene::release() {
  if (geometry_) rtcReleaseGeometry(geometry_);
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
  geometry_ = nullptr;
  scene_ = nullptr;
  device_ = nullptr;
  vertices_.clear();
}

void EmbreeScene::update(std::span<const Imath::V3f> open, std::span<const Imath::V3f> close) {
  const int steps = close.empty() ? 1 : 2;
  if (steps != time_steps()) {
    if (refit_)
      throw std::invalid_argument("EmbreeScene::update: a refitted BVH cannot change its time steps");
    rtcSetGeometryTimeStepCount(geometry_, static_cast<unsigned>(steps));
    // Embree forgets the second step's buffer when the count drops to one: set it anew.
    if (steps == 2) vertices_.push_back(new_vertex_buffer(geometry_, 1, vertex_count_));
    else vertices_.resize(1);
    check(device_, "time step count");
  }
  for (int step = 0; step < time_steps(); ++step) {
    const std::span<const Imath::V3f> p = step == 0 ? open : close;
    if (static_cast<int>(p.size()) != vertex_count_)
      throw std::invalid_argument("EmbreeScene::update: got " + std::to_string(p.size()) +
                                  " positions, expected " + std::to_string(vertex_count_));
    float* vertices = vertices_[step];
    for (int i = 0; i < vertex_count_; ++i) {
      if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y) || !std::isfinite(p[i].z))
        throw std::invalid_argument("EmbreeScene::update: non-finite position at vertex " +
                                    std::to_string(i));
      vertices[3 * i + 0] = p[i].x;
      vertices[3 * i + 1] = p[i].y;
      vertices[3 * i + 2] = p[i].z;
    }
    rtcUpdateGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, static_cast<unsigned>(step));
  }
  rtcCommitGeometry(geometry_);
  rtcCommitScene(scene_);
  check(device_, "per-frame commit");
  // The first frame's positions are built into a tree (the constructor's all-zero vertices
  // would give a useless one to refit); later commits refit it.
  if (refit_after_first_update_) {
    rtcSetGeometryBuildQuality(geometry_, RTC_BUILD_QUALITY_REFIT);
    refit_after_first_update_ = false;
  }
}

std::optional<SurfaceHit> EmbreeScene::intersect(const Imath::V3f& o, const Imath::V3f& d,
                                                 float tnear, float tfar,
                                                 bool through_shadow_transparent, float time) const {
  QueryContext ctx;
  rtcInitIntersectContext(&ctx.embree);
  ctx.through_shadow_transparent = through_shadow_transparent;
  RTCRayHit rh{};
  rh.ray.org_x = o.x;
  rh.ray.org_y = o.y;
  rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x;
  rh.ray.dir_y = d.y;
  rh.ray.dir_z = d.z;
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = time;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx.embree, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  SurfaceHit h;
  h.t = rh.ray.tfar;
  h.prim_id = rh.hit.primID;
  h.u = rh.hit.u;
  h.v = rh.hit.v;
  const Imath::V3f ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const float len = ng.length();
  h.geometric_normal = len > 0.0f ? ng / len : Imath::V3f(0, 0, 1);
  return h;
}


void EmbreeScene::set_shadow_transparent(std::vector<unsigned char> per_triangle) {
  if (per_triangle.size() != triangle_count_)
    throw std::invalid_argument("EmbreeScene::set_shadow_transparent: one flag per triangle expected");
  const bool any = std::any_of(per_triangle.begin(), per_triangle.end(), [](unsigned char f) { return f != 0; });
  filters_.shadow_transparent = any ? std::move(per_triangle) : std::vector<unsigned char>{};
  install_filters();
}

void EmbreeScene::set_cutout(std::vector<unsigned char> per_triangle, SolidAt solid_at) {
  if (per_triangle.size() != triangle_count_)
    throw std::invalid_argument("EmbreeScene::set_cutout: one flag per triangle expected");
  const bool any = std::any_of(per_triangle.begin(), per_triangle.end(), [](unsigned char f) { return f != 0; });
  if (any && !solid_at) throw std::invalid_argument("EmbreeScene::set_cutout: no test for the cutout triangles");
  filters_.cutout = any ? std::move(per_triangle) : std::vector<unsigned char>{};
  filters_.solid_at = any ? std::move(solid_at) : SolidAt{};
  install_filters();
}

void EmbreeScene::install_filters() {
  const bool any = !filters_.shadow_transparent.empty() || !filters_.cutout.empty();
  rtcSetGeometryUserData(geometry_, any ? &filters_ : nullptr);
  rtcSetGeometryOccludedFilterFunction(geometry_, any ? filter_hits : nullptr);
  rtcSetGeometryIntersectFilterFunction(geometry_, any ? filter_hits : nullptr);
  rtcCommitGeometry(geometry_);
  rtcCommitScene(scene_);
  check(device_, "filters");
}

bool EmbreeScene::occluded(const Imath::V3f& o, const Imath::V3f& d, float tnear,
                           float tfar, float time) const {
  QueryContext ctx;
  rtcInitIntersectContext(&ctx.embree);
  ctx.through_shadow_transparent = true;
  RTCRay r{};
  r.org_x = o.x;
  r.org_y = o.y;
  r.org_z = o.z;
  r.dir_x = d.x;
  r.dir_y = d.y;
  r.dir_z = d.z;
  r.tnear = tnear;
  r.tfar = tfar;
  r.mask = 0xFFFFFFFFu;
  r.flags = 0;
  r.time = time;
  rtcOccluded1(scene_, &ctx.embree, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

}  // namespace mien::render
