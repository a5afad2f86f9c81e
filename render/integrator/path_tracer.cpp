#include "render/integrator/path_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "render/integrator/bsdf.h"
#include "render/integrator/sampler.h"

namespace mien::render {

namespace {

using Imath::V3f;

inline float power_heuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 + b2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
}

inline V3f mul(const V3f& a, const V3f& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

struct Shading {
  V3f p, ng, ns;  // ng, ns face the incoming side
  const Material* material;
};

Shading shade(const SceneView& v, const SurfaceHit& h, const V3f& wo) {
  const auto& tri = v.topology->triangles[h.prim_id];
  const V3f& p0 = v.positions[tri[0]];
  const V3f& p1 = v.positions[tri[1]];
  const V3f& p2 = v.positions[tri[2]];
  const float w = 1.0f - h.u - h.v;
  Shading s;
  s.p = p0 * w + p1 * h.u + p2 * h.v;
  V3f ng = (p1 - p0).cross(p2 - p0);
  const float len = ng.length();
  ng = len > 0.0f ? ng / len : h.geometric_normal;
  if (ng.dot(wo) < 0.0f) ng = -ng;
  V3f ns = v.normals[tri[0]] * w + v.normals[tri[1]] * h.u + v.normals[tri[2]] * h.v;
  const float nl = ns.length();
  ns = nl > 0.0f ? ns / nl : ng;
  if (ns.dot(ng) < 0.0f) ns = -ns;
  // Near silhouettes the interpolated normal can face away from the viewer although the
  // triangle does not; the BSDF is zero for n·wo <= 0, so such hits would render black. Fall
  // back to the geometric normal there.
  if (ns.dot(wo) <= 0.0f) ns = ng;
  s.ng = ng;
  s.ns = ns;
  s.material = &v.materials[v.topology->triangle_material[h.prim_id]];
  return s;
}

struct SampleResult {
  V3f radiance{0.0f};
  bool hit = false;
  V3f albedo{0.0f};
  V3f normal{0.0f};
};

SampleResult trace(const SceneView& v, const IntegratorSettings& cfg, Ray ray,
                   SampleStream& rng) {
  SampleResult out;
  V3f beta(1.0f);
  float prev_bsdf_pdf = 0.0f;
  bool camera_ray = true;  // emission seen directly by the camera has no competing strategy
  const float inf = std::numeric_limits<float>::infinity();
  const float eps = v.ray_epsilon;
  const float light_area = v.light.area();
  const V3f light_n = v.light.normal();

  for (int depth = 0;; ++depth) {
    const float tnear = depth == 0 ? 0.0f : eps;
    const auto hit = v.embree->intersect(ray.origin, ray.direction, tnear, inf);
    const auto light_t = v.light.intersect(ray.origin, ray.direction);
    if (light_t && (!hit || *light_t < hit->t)) {
      float w = 1.0f;
      if (!camera_ray) {
        const float cos_l = -ray.direction.dot(light_n);
        const float light_pdf = (*light_t) * (*light_t) / (std::max(cos_l, 1e-8f) * light_area);
        w = power_heuristic(prev_bsdf_pdf, light_pdf);
      }
      out.radiance += mul(beta, v.light.radiance) * w;
      break;
    }
    if (!hit) {
      out.radiance += mul(beta, v.environment.radiance(ray.direction));
      break;
    }
    const V3f wo = -ray.direction;
    const Shading s = shade(v, *hit, wo);
    if (depth == 0) {
      out.hit = true;
      out.albedo = s.material->base_color;
      out.normal = s.ns;
    }
    if (depth >= cfg.max_depth) break;

    const SurfaceBsdf bsdf(*s.material, s.ns, wo);
    const V3f origin = s.p + s.ng * eps;

    // Next-event estimation on the area light.
    {
      const float ua = rng.next(), ub = rng.next();
      const V3f pl = v.light.point(ua, ub);
      V3f wi = pl - origin;
      const float dist2 = wi.length2();
      const float dist = std::sqrt(dist2);
      wi /= dist;
      const float cos_l = -wi.dot(light_n);
      if (cos_l > 0.0f && wi.dot(s.ng) > 0.0f) {
        const V3f f = bsdf.eval(wi);
        if (f.x + f.y + f.z > 0.0f &&
            !v.embree->occluded(origin, wi, 0.0f, dist * (1.0f - 1e-4f))) {
          const float light_pdf = dist2 / (cos_l * light_area);
          const float w = power_heuristic(light_pdf, bsdf.pdf(wi));
          out.radiance += mul(mul(beta, f), v.light.radiance) * (s.ns.dot(wi) * w / light_pdf);
        }
      }
    }

    // Continue the path by sampling the BSDF.
    const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
    const BsdfSample bs = bsdf.sample(u0, u1, u2);
    if (bs.pdf <= 0.0f || bs.wi.dot(s.ng) <= 0.0f) break;
    beta = mul(beta, bs.f) * (s.ns.dot(bs.wi) / bs.pdf);
    prev_bsdf_pdf = bs.pdf;
    camera_ray = false;
    ray = {origin, bs.wi};

    if (depth + 1 >= cfg.russian_roulette_depth) {
      const float m = std::max({beta.x, beta.y, beta.z});
      const float q = std::max(0.05f, 1.0f - m);
      if (rng.next() < q) break;
      beta /= (1.0f - q);
    }
  }
  return out;
}

}  // namespace

PathTracer::PathTracer(const IntegratorSettings& s) : settings_(s) {
  if (s.width <= 0 || s.height <= 0 || s.samples_per_pixel <= 0 || s.max_depth < 0 ||
      s.russian_roulette_depth < 0)
    throw std::invalid_argument(
        "IntegratorSettings: width, height and samples_per_pixel must be > 0, max_depth and "
        "russian_roulette_depth >= 0");
}

void PathTracer::render(const SceneView& v, int frame_number, FrameImage& out) const {
  if (!v.embree || !v.topology || v.positions.size() != static_cast<std::size_t>(v.topology->vertex_count) ||
      v.normals.size() != v.positions.size())
    throw std::invalid_argument("PathTracer::render: inconsistent SceneView");
  for (int m : v.topology->triangle_material)
    if (m < 0 || static_cast<std::size_t>(m) >= v.materials.size())
      throw std::invalid_argument("PathTracer::render: material index out of range");

  const IntegratorSettings cfg = settings_;
  out.resize(cfg.width, cfg.height);
  out.frame_number = frame_number;
  const float inv_spp = 1.0f / static_cast<float>(cfg.samples_per_pixel);

  tbb::parallel_for(tbb::blocked_range<int>(0, cfg.height, 1), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < cfg.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * cfg.width + x;
        V3f sum(0.0f), albedo(0.0f), normal(0.0f);
        int hits = 0;
        for (int s = 0; s < cfg.samples_per_pixel; ++s) {
          SampleStream rng(frame_number, x, y, s);
          const float jx = rng.next(), jy = rng.next();
          const Ray ray = v.camera.generate(static_cast<float>(x) + jx, static_cast<float>(y) + jy,
                                            cfg.width, cfg.height);
          const SampleResult r = trace(v, cfg, ray, rng);
          // Guard against NaN/inf from degenerate geometry: drop the sample's radiance.
          if (std::isfinite(r.radiance.x) && std::isfinite(r.radiance.y) && std::isfinite(r.radiance.z))
            sum += r.radiance;
          if (r.hit) {
            ++hits;
            albedo += r.albedo;
            normal += r.normal;
          }
        }
        out.beauty[3 * i + 0] = sum.x * inv_spp;
        out.beauty[3 * i + 1] = sum.y * inv_spp;
        out.beauty[3 * i + 2] = sum.z * inv_spp;
        out.alpha[i] = static_cast<float>(hits) * inv_spp;
        if (hits > 0) {
          albedo /= static_cast<float>(hits);
          const float nl = normal.length();
          if (nl > 0.0f) normal /= nl;
        }
        out.albedo[3 * i + 0] = albedo.x;
        out.albedo[3 * i + 1] = albedo.y;
        out.albedo[3 * i + 2] = albedo.z;
        out.normal[3 * i + 0] = normal.x;
        out.normal[3 * i + 1] = normal.y;
        out.normal[3 * i + 2] = normal.z;
        const Ray centre = v.camera.generate(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f,
                                             cfg.width, cfg.height);
        const auto h = v.embree->intersect(centre.origin, centre.direction, 0.0f,
                                           std::numeric_limits<float>::infinity());
        out.depth[i] = h ? h->t : std::numeric_limits<float>::infinity();
      }
    }
  });
}

}  // namespace mien::render
