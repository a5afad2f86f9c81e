#include "render/integrator/path_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "render/integrator/bsdf.h"
#include "render/integrator/dielectric.h"
#include "render/integrator/sampler.h"
#include "render/integrator/subsurface.h"
#include "render/scene/tangents.h"

namespace mien::render {

namespace {

using Imath::V3f;

// The camera path takes the cornea's reflection at least this often: with Fresnel's 2.5 % at
// normal incidence, 16 samples a pixel would find the key light's mirror image in few pixels
// (a sparse speckle instead of a highlight); a quarter of them keeps three quarters for the
// iris behind.
constexpr float kCorneaReflectProbability = 0.25f;

// Shadow rays towards an environment light per path vertex: the portrait rig's three (one per
// light), so a studio environment costs what the rig does. With one, the head at 8 spp was
// visibly grainier under the studio than under the rig: one direction had to find the key,
// fill or rim softbox, and the rim's is below most of the face's horizon.
constexpr int kEnvironmentSamples = 3;

inline float power_heuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 + b2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
}

inline V3f mul(const V3f& a, const V3f& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

struct Shading {
  V3f p, ng, ns;  // ng, ns face the incoming side
  bool front = true;  // wo is on the outside (the triangle's winding is counter-clockwise from there)
  const Material* material;
};

// A refined vertex's position and shading normal at `time` in the shutter (0 its open, 1 its
// close), interpolated linearly as Embree interpolates the two time steps.
V3f position_at(const SceneView& v, int i, float time) {
  if (v.positions_close.empty()) return v.positions[i];
  return v.positions[i] * (1.0f - time) + v.positions_close[i] * time;
}
V3f normal_at(const SceneView& v, int i, float time) {
  if (v.normals_close.empty()) return v.normals[i];
  return v.normals[i] * (1.0f - time) + v.normals_close[i] * time;
}

Shading shade(const SceneView& v, const SurfaceHit& h, const V3f& wo, float time) {
  const auto& tri = v.topology->triangles[h.prim_id];
  const V3f p0 = position_at(v, tri[0], time);
  const V3f p1 = position_at(v, tri[1], time);
  const V3f p2 = position_at(v, tri[2], time);
  const float w = 1.0f - h.u - h.v;
  Shading s;
  s.p = p0 * w + p1 * h.u + p2 * h.v;
  V3f ng = (p1 - p0).cross(p2 - p0);
  const float len = ng.length();
  ng = len > 0.0f ? ng / len : h.geometric_normal;
  s.front = ng.dot(wo) >= 0.0f;
  if (!s.front) ng = -ng;
  V3f ns = normal_at(v, tri[0], time) * w + normal_at(v, tri[1], time) * h.u + normal_at(v, tri[2], time) * h.v;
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

// The texture coordinates at a hit and how many of them a unit of length on the surface spans
// there (from the triangle's areas in (s, t) and in space), for the map's filter footprint.
struct SurfaceCoordinates {
  Imath::V2f st{0.0f};
  float per_length = 0.0f;
};

SurfaceCoordinates surface_coordinates(const SceneView& v, const SurfaceHit& h, float time) {
  const auto& tri = v.topology->triangles[h.prim_id];
  const auto& uv = v.topology->triangle_uvs[h.prim_id];
  const Imath::V2f& t0 = v.topology->uvs[uv[0]];
  const Imath::V2f& t1 = v.topology->uvs[uv[1]];
  const Imath::V2f& t2 = v.topology->uvs[uv[2]];
  SurfaceCoordinates c;
  c.st = t0 * (1.0f - h.u - h.v) + t1 * h.u + t2 * h.v;
  const float st_area = std::abs((t1 - t0).cross(t2 - t0));
  const V3f p0 = position_at(v, tri[0], time);
  const float area = (position_at(v, tri[1], time) - p0).cross(position_at(v, tri[2], time) - p0).length();
  c.per_length = area > 0.0f ? std::sqrt(st_area / area) : 0.0f;
  return c;
}

// What a material's normal and occlusion maps read at a hit (Material::normal_map,
// occlusion_map).
struct SurfaceDetail {
  std::optional<V3f> tangent_normal;  // (2 rgb - 1) (scale, scale, 1); none without a normal map
  float occlusion = 1.0f;             // 1 + strength (red - 1); 1 without an occlusion map
};

// The material at a hit with its maps applied, and its detail maps' values; `footprint` is the
// width on the surface the lookup filters over (scene units).
Material mapped_material(const SceneView& v, const Material& m, const SurfaceHit& h, float footprint, float time,
                         SurfaceDetail& detail) {
  Material out = m;
  const SurfaceCoordinates c = surface_coordinates(v, h, time);
  const float width = footprint * c.per_length;
  const auto lookup = [&](int map) { return v.textures->lookup(static_cast<std::size_t>(map), c.st, width); };
  if (m.normal_map >= 0) {
    const V3f texel = lookup(m.normal_map);
    detail.tangent_normal = V3f((2.0f * texel.x - 1.0f) * m.normal_scale, (2.0f * texel.y - 1.0f) * m.normal_scale,
                                2.0f * texel.z - 1.0f);
  }
  if (m.occlusion_map >= 0)
    detail.occlusion = std::clamp(1.0f + m.occlusion_strength * (lookup(m.occlusion_map).x - 1.0f), 0.0f, 1.0f);
  if (m.emission_map >= 0) {
    const V3f e = mul(lookup(m.emission_map), m.emission);
    out.emission = V3f(std::max(e.x, 0.0f), std::max(e.y, 0.0f), std::max(e.z, 0.0f));
  }
  if (m.base_color_map >= 0) {
    V3f a = v.textures->lookup(static_cast<std::size_t>(m.base_color_map), c.st, width);
    if (m.maps_scale_constants) a = mul(a, m.base_color);
    out.base_color = V3f(std::clamp(a.x, 0.0f, 1.0f), std::clamp(a.y, 0.0f, 1.0f), std::clamp(a.z, 0.0f, 1.0f));
  }
  if (m.metallic_map >= 0) {
    const float k = v.textures->lookup(static_cast<std::size_t>(m.metallic_map), c.st, width).x;
    out.metallic = std::clamp(m.maps_scale_constants ? k * m.metallic : k, 0.0f, 1.0f);
  }
  if (m.roughness_map >= 0) {
    // Clamped as MaterialLibrary clamps the constants.
    const float texel = v.textures->lookup(static_cast<std::size_t>(m.roughness_map), c.st, width).x;
    const float r = std::clamp(m.maps_scale_constants ? texel * m.roughness : texel, 0.02f, 1.0f);
    out.specular_lobe_2_roughness = std::clamp(m.specular_lobe_2_roughness * r / m.roughness, 0.02f, 1.0f);
    out.roughness = r;
  }
  return out;
}

// The frame's tangent frames (vertex_tangents) at the shutter's open and, with motion blur, its
// close; both empty when no material has a normal map.
struct TangentFrames {
  std::vector<Imath::V4f> open, close;
};

// The shading normal with a normal map's tangent-space normal applied: in the frame of the
// interpolated tangent (made perpendicular to the shading normal) and the bitangent
// w cross(n, tangent) of the outward normal n. A normal that would face away from the viewer or
// below the triangle keeps the unmapped one (the BSDF is zero past n·wo = 0).
V3f mapped_normal(const SceneView& v, const TangentFrames& frames, const SurfaceHit& h, const Shading& s,
                  const V3f& wo, const V3f& tangent_normal, float time) {
  const auto& uv = v.topology->triangle_uvs[h.prim_id];
  const float w[3] = {1.0f - h.u - h.v, h.u, h.v};
  Imath::V4f t(0.0f);
  for (int k = 0; k < 3; ++k) {
    const Imath::V4f at = frames.close.empty() ? frames.open[uv[k]]
                                                : frames.open[uv[k]] * (1.0f - time) + frames.close[uv[k]] * time;
    t += at * w[k];
  }
  V3f tangent = V3f(t.x, t.y, t.z) - s.ns * s.ns.dot(V3f(t.x, t.y, t.z));
  const float len = tangent.length();
  if (!(len > 0.0f)) return s.ns;
  tangent /= len;
  const V3f outward = s.front ? s.ns : -s.ns;
  const V3f bitangent = outward.cross(tangent) * (t.w < 0.0f ? -1.0f : 1.0f);
  V3f n = tangent * tangent_normal.x + bitangent * tangent_normal.y + s.ns * tangent_normal.z;
  const float nl = n.length();
  if (!(nl > 0.0f)) return s.ns;
  n /= nl;
  return n.dot(s.ng) > 0.0f && n.dot(wo) > 0.0f ? n : s.ns;
}

struct SampleResult {
  // The subject's radiance by first-bounce lobe: diffuse, specular, subsurface.
  V3f diffuse{0.0f}, specular{0.0f}, subsurface{0.0f};
  V3f emission{0.0f};                 // emitted by the first surface the camera sees
  V3f background{0.0f};               // radiance of a camera ray that missed the subject
  int material = -1;                  // first hit's material, -1 for a miss
  V3f albedo{0.0f};
  V3f normal{0.0f};
};

// `time` in [0, 1]: the camera sample's moment in the shutter, for every ray of its path.
SampleResult trace(const SceneView& v, const TangentFrames& tangents, const IntegratorSettings& cfg, Ray ray,
                   SampleStream& rng, float time) {
  SampleResult out;
  // Path throughput after the first hit, split by the lobe the first bounce took; the AOVs
  // diffuse, specular and subsurface then add up to the beauty sample by sample.
  V3f beta_diffuse(0.0f), beta_specular(0.0f), beta_subsurface(0.0f);
  // Where radiance reaching the current vertex goes: at the first surface vertex (split) the
  // lobes of the BSDF value say; out of a subsurface walk from the first vertex, all of it into
  // the subsurface AOV; after a bounce, the lobes' throughputs carry the split. `scale` is the
  // walk's weight out of a subsurface walk, 1 otherwise.
  struct Route {
    bool split = false;
    bool first_walk = false;
    V3f scale{1.0f};
  };
  // The camera path's weight through the cornea before its first scattering vertex (1 without
  // a cornea; dielectric.h's sample weight otherwise).
  float camera_weight = 1.0f;
  const auto deposit = [&](const Route& route, const BsdfValue& f, const V3f& rest) {
    if (route.split) {
      out.diffuse += mul(f.diffuse, rest) * camera_weight;
      out.specular += mul(f.specular, rest) * camera_weight;
      return;
    }
    const V3f fr = mul(route.scale, mul(f.sum(), rest));
    if (route.first_walk) {
      out.subsurface += fr * camera_weight;
    } else {
      out.diffuse += mul(beta_diffuse, fr);
      out.specular += mul(beta_specular, fr);
      out.subsurface += mul(beta_subsurface, fr);
    }
  };
  const auto scale_throughput = [&](const V3f& g) {
    beta_diffuse = mul(beta_diffuse, g);
    beta_specular = mul(beta_specular, g);
    beta_subsurface = mul(beta_subsurface, g);
  };
  const BsdfValue unit{V3f(0.5f), V3f(0.5f)};  // sum() = 1, for emission reached after a bounce
  float prev_bsdf_pdf = 0.0f;
  // Whether a vertex other than a smooth dielectric has been met. Until then the path is the
  // camera's, seen through the cornea: the first scattering vertex splits the AOVs, and light
  // reached through delta vertices alone (the cornea's wet highlight) is specular, in full (no
  // light sampling competes).
  bool scattered = false;
  const auto emitted = [&](const V3f& radiance, float light_pdf) {
    if (!scattered)
      out.specular += radiance * camera_weight;
    else
      deposit(Route{}, unit, radiance * power_heuristic(prev_bsdf_pdf, light_pdf));
  };
  const float inf = std::numeric_limits<float>::infinity();
  const float eps = v.ray_epsilon;
  float path_length = 0.0f;  // from the camera to the current vertex, for the maps' footprint
  // Occlusion maps (glTF's occlusionTexture) scale the indirect and ambient light only: all
  // light but an area light's reaching a vertex straight from the light, sampled or hit. The
  // product of the occlusion of the path's vertices before the current one, and of those before
  // the last of them (the one the ray that reaches the current vertex left).
  float occlusion = 1.0f, occlusion_before_last = 1.0f;
  // The camera saw scenery first (Material::scenery): the path's light is the background's. (The
  // backdrop reflected in the cornea stays the eye's.)
  bool scenery = false;

  // Next-event estimation on every area light (a studio rig has a few; one shadow ray each
  // is less noisy than picking one at random), MIS-weighted against the lobe's own sampling.
  // `ambient`: the occlusion the environment's light takes at this vertex (the area lights' is
  // `occlusion`, that of the vertices before it).
  const auto sample_lights = [&](const auto& lobe, const Shading& s, const V3f& origin, const Route& route, float ambient) {
    for (const RectLight& l : v.lights) {
      const V3f light_n = l.normal();
      const float ua = rng.next(), ub = rng.next();
      const V3f pl = l.point(ua, ub);
      V3f wi = pl - origin;
      const float dist2 = wi.length2();
      const float dist = std::sqrt(dist2);
      wi /= dist;
      const float cos_l = -wi.dot(light_n);
      if (cos_l > 0.0f && wi.dot(s.ng) > 0.0f) {
        const BsdfValue f = lobe.eval_lobes(wi);
        const V3f fs = f.sum();
        if (fs.x + fs.y + fs.z > 0.0f &&
            !v.embree->occluded(origin, wi, 0.0f, dist * (1.0f - 1e-4f), time)) {
          const float light_pdf = dist2 / (cos_l * l.area());
          const float w = power_heuristic(light_pdf, lobe.pdf(wi));
          deposit(route, f, l.radiance * (s.ns.dot(wi) * w * occlusion / light_pdf));
        }
      }
    }
    // kEnvironmentSamples shadow rays towards directions drawn from the environment map's
    // distribution: one strategy of kEnvironmentSamples draws, its density that many times the
    // map's in the power heuristic (Veach's sample counts).
    if (const EnvironmentMap* env = v.environment.sampled())
      for (int i = 0; i < kEnvironmentSamples; ++i) {
        const float ua = rng.next(), ub = rng.next();
        const EnvironmentSample e = env->sample(ua, ub);
        if (!(e.pdf > 0.0f && e.direction.dot(s.ng) > 0.0f)) continue;
        const BsdfValue f = lobe.eval_lobes(e.direction);
        const V3f fs = f.sum();
        if (fs.x + fs.y + fs.z > 0.0f && !v.embree->occluded(origin, e.direction, 0.0f, inf, time)) {
          const float n_pdf = kEnvironmentSamples * e.pdf;
          const float w = power_heuristic(n_pdf, lobe.pdf(e.direction));
          deposit(route, f, e.radiance * (s.ns.dot(e.direction) * w * ambient / n_pdf));
        }
      }
  };

  for (int depth = 0;; ++depth) {
    const float tnear = depth == 0 ? 0.0f : eps;
    // After the first scattering vertex the cornea is not there, as for shadow rays: light
    // through it is found by light sampling alone (reaching a light through it as well would
    // count that light twice).
    const auto hit = v.embree->intersect(ray.origin, ray.direction, tnear, inf, scattered, time);
    // The nearest light in front of the surface hit, if any.
    std::size_t light = v.lights.size();
    float light_t = hit ? hit->t : inf;
    for (std::size_t i = 0; i < v.lights.size(); ++i)
      if (const auto t = v.lights[i].intersect(ray.origin, ray.direction); t && *t < light_t) {
        light_t = *t;
        light = i;
      }
    if (light < v.lights.size()) {
      const RectLight& l = v.lights[light];
      if (depth == 0) {  // emission seen by the camera has no competing strategy
        out.background = l.radiance;
      } else {
        const float cos_l = -ray.direction.dot(l.normal());
        emitted(l.radiance * occlusion_before_last, light_t * light_t / (std::max(cos_l, 1e-8f) * l.area()));
      }
      break;
    }
    if (!hit) {
      if (depth == 0)
        out.background = v.environment.radiance(ray.direction);
      else  // a gradient is not light-sampled: the BSDF ray takes it all
        emitted(v.environment.radiance(ray.direction) * occlusion,
                v.environment.sampled() ? kEnvironmentSamples * v.environment.sampled()->pdf(ray.direction) : 0.0f);
      break;
    }
    const V3f wo = -ray.direction;
    path_length += hit->t;
    Shading s = shade(v, *hit, wo, time);
    Material mapped;
    SurfaceDetail detail;
    if (s.material->has_maps()) {
      mapped = mapped_material(v, *s.material, *hit, v.pixel_angle * path_length, time, detail);
      s.material = &mapped;
      if (detail.tangent_normal) s.ns = mapped_normal(v, tangents, *hit, s, wo, *detail.tangent_normal, time);
    }
    if (depth == 0 && s.material->scenery) scenery = true;
    if (!scattered && !scenery) {  // the first hit, or the first seen through the cornea
      out.material = v.topology->triangle_material[hit->prim_id];
      out.albedo = s.material->base_color;
      out.normal = s.ns;
    }
    // A surface's emission is found by BSDF rays alone (no light sampling competes: full
    // weight), as light other than the area lights' (occlusion above).
    if (s.material->emits()) {
      if (!scattered)
        out.emission += s.material->emission * camera_weight;
      else
        deposit(Route{}, unit, s.material->emission * occlusion);
    }
    if (depth >= cfg.max_depth) break;

    if (s.material->is_dielectric()) {
      // Reflect or refract; no light sampling through a delta lobe. Where the smooth normal
      // would send the sample to the wrong side of the triangle, the flat one decides.
      const float u = rng.next();
      const auto wrong_side = [&](const DielectricSample& d) { return (d.wi.dot(s.ng) > 0.0f) != d.reflected; };
      const auto sample = [&](const V3f& n) {
        return SmoothDielectric(wo, n, s.material->dielectric_ior, s.front).sample(u, kCorneaReflectProbability);
      };
      DielectricSample d = sample(s.ns);
      if (wrong_side(d)) d = sample(s.ng);
      if (wrong_side(d)) break;
      camera_weight *= d.weight;
      ray = {s.p + s.ng * (d.reflected ? eps : -eps), d.wi};
      continue;
    }

    const SurfaceBsdf bsdf(*s.material, s.ns, wo);
    const V3f origin = s.p + s.ng * eps;
    const float ambient = occlusion * detail.occlusion;
    sample_lights(bsdf, s, origin, Route{!scattered, false, V3f(1.0f)}, ambient);

    // A subsurface material walks at every vertex, whichever lobe the path goes on with: the
    // light leaving the walk is sampled each time (choosing between the walk and the specular
    // first left ~10 % of the camera samples without the skin's direct light, a visible grain).
    // Into the medium through the boundary's transmission, a walk to where the light leaves,
    // and light sampling there through the exit lobe: the walk and its exit are this vertex's
    // scattering (depth counts them once).
    std::optional<WalkExit> walk;
    Shading exit;
    V3f walk_weight(0.0f);
    if (s.material->has_subsurface()) {
      const SubsurfaceMedium medium =
          subsurface_medium(s.material->base_color, s.material->mean_free_path_mm * v.millimetre);
      const V3f into = refract_into(wo, s.ns, ior_from_f0(s.material->specular_f0));
      const WalkBoundary own{v.topology->triangle_material, v.topology->triangle_material[hit->prim_id]};
      if (into.dot(s.ng) < 0.0f)
        walk = random_walk(*v.embree, s.p - s.ng * eps, into, medium, rng, time,
                           s.material->subsurface_own_surface ? &own : nullptr);
      if (walk) {
        walk_weight = walk->weight * bsdf.subsurface_transmission();
        exit = shade(v, walk->hit, walk->direction, time);  // normals on the outside
        sample_lights(ExitLobe(exit.ns), exit, exit.p + exit.ng * eps, Route{false, !scattered, walk_weight}, ambient);
      }
    }

    // Continue the path by sampling the BSDF.
    const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
    const BsdfSample bs = bsdf.sample(u0, u1, u2);
    if (bs.pdf <= 0.0f) break;
    if (bs.subsurface) {
      // On from the walk's exit.
      if (!walk) break;
      const V3f g = walk_weight / bs.pdf;
      if (!scattered) {
        beta_subsurface = g * camera_weight;
      } else {
        scale_throughput(g);
      }
      const ExitLobe lobe(exit.ns);
      const V3f wi = lobe.sample(u1, u2);
      if (wi.dot(exit.ng) <= 0.0f) break;
      prev_bsdf_pdf = lobe.pdf(wi);  // the exit lobe's f cos / pdf is 1
      ray = {exit.p + exit.ng * eps, wi};
    } else {
      if (bs.wi.dot(s.ng) <= 0.0f) break;
      const float cos_over_pdf = s.ns.dot(bs.wi) / bs.pdf;
      if (!scattered) {
        beta_diffuse = bs.f_lobes.diffuse * (cos_over_pdf * camera_weight);
        beta_specular = bs.f_lobes.specular * (cos_over_pdf * camera_weight);
      } else {
        scale_throughput(bs.f * cos_over_pdf);
      }
      prev_bsdf_pdf = bs.pdf;
      ray = {origin, bs.wi};
    }
    scattered = true;
    occlusion_before_last = occlusion;
    occlusion = ambient;

    if (depth + 1 >= cfg.russian_roulette_depth) {
      const V3f beta = beta_diffuse + beta_specular + beta_subsurface;
      const float m = std::max({beta.x, beta.y, beta.z});
      const float q = std::max(0.05f, 1.0f - m);
      if (rng.next() < q) break;
      beta_diffuse /= (1.0f - q);
      beta_specular /= (1.0f - q);
      beta_subsurface /= (1.0f - q);
    }
  }
  if (scenery) {
    out.background = out.diffuse + out.specular + out.subsurface + out.emission;
    out.diffuse = out.specular = out.subsurface = out.emission = V3f(0.0f);
  }
  return out;
}

bool finite(const V3f& c) { return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z); }

void store(std::vector<float>& rgb, std::size_t i, const V3f& c) {
  rgb[3 * i + 0] = c.x;
  rgb[3 * i + 1] = c.y;
  rgb[3 * i + 2] = c.z;
}

}  // namespace

PathTracer::PathTracer(const IntegratorSettings& s) : settings_(s), filter_(s.pixel_filter_width) {
  if (s.width <= 0 || s.height <= 0 || s.samples_per_pixel <= 0 || s.max_depth < 0 ||
      s.russian_roulette_depth < 0)
    throw std::invalid_argument(
        "IntegratorSettings: width, height and samples_per_pixel must be > 0, max_depth and "
        "russian_roulette_depth >= 0");
  SobolMatrices::get();  // a missing or malformed direction table is refused before any render
}

void PathTracer::render(const SceneView& v, int frame_number, FrameImage& out) const {
  const bool motion = !v.positions_close.empty();
  if (!v.embree || !v.topology || v.positions.size() != static_cast<std::size_t>(v.topology->vertex_count) ||
      v.normals.size() != v.positions.size() ||
      (motion && (v.positions_close.size() != v.positions.size() || v.normals_close.size() != v.positions.size())) ||
      v.embree->time_steps() != (motion ? 2 : 1))
    throw std::invalid_argument("PathTracer::render: inconsistent SceneView");
  for (int m : v.topology->triangle_material)
    if (m < 0 || static_cast<std::size_t>(m) >= v.materials.size())
      throw std::invalid_argument("PathTracer::render: material index out of range");
  for (const Material& m : v.materials)
    for (int map : {m.base_color_map, m.roughness_map, m.metallic_map, m.normal_map, m.occlusion_map, m.emission_map})
      if (map >= 0 && (!v.textures || static_cast<std::size_t>(map) >= v.textures->size() ||
                       v.topology->triangle_uvs.size() != v.topology->triangles.size() ||
                       !(m.roughness > 0.0f)))
        throw std::invalid_argument("PathTracer::render: material '" + m.name +
                                    "' has a map but the view has no such map or no texture coordinates");

  const bool emission = std::any_of(v.materials.begin(), v.materials.end(), [](const Material& m) { return m.emits(); });
  if (v.lights.empty() && !v.environment.sampled() && !emission)
    throw std::invalid_argument("PathTracer::render: no area light, no sampled environment and no emitting material");
  TangentFrames tangents;
  if (std::any_of(v.materials.begin(), v.materials.end(), [](const Material& m) { return m.normal_map >= 0; })) {
    tangents.open = vertex_tangents(*v.topology, v.positions, v.normals);
    if (motion) tangents.close = vertex_tangents(*v.topology, v.positions_close, v.normals_close);
  }
  const IntegratorSettings cfg = settings_;
  // The subject's materials have id layers; the scenery's, after them, none.
  const std::size_t parts = static_cast<std::size_t>(
      std::find_if(v.materials.begin(), v.materials.end(), [](const Material& m) { return m.scenery; }) - v.materials.begin());
  if (std::any_of(v.materials.begin() + static_cast<std::ptrdiff_t>(parts), v.materials.end(),
                  [](const Material& m) { return !m.scenery; }))
    throw std::invalid_argument("PathTracer::render: a subject material after the scenery's");
  out.resize(cfg.width, cfg.height, parts);
  out.beauty_even.assign(cfg.half_buffers ? 3 * out.pixel_count() : 0, 0.0f);
  out.emission.assign(emission ? 3 * out.pixel_count() : 0, 0.0f);
  out.frame_number = frame_number;
  out.part_names.clear();
  for (std::size_t m = 0; m < parts; ++m) out.part_names.push_back(v.materials[m].name);
  out.world_to_camera = v.camera.world_to_camera();
  out.world_to_ndc = v.camera.world_to_ndc(cfg.width, cfg.height);
  const float inv_spp = 1.0f / static_cast<float>(cfg.samples_per_pixel);
  const bool thin_lens = v.camera.lens().aperture_radius() > 0.0f;

  tbb::parallel_for(tbb::blocked_range<int>(0, cfg.height, 1), [&](const tbb::blocked_range<int>& rows) {
    std::vector<int> part_hits(parts);
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < cfg.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * cfg.width + x;
        V3f diffuse(0.0f), specular(0.0f), subsurface(0.0f), emitted(0.0f), background(0.0f), albedo(0.0f), normal(0.0f);
        V3f even(0.0f);  // the even-numbered samples' beauty (half_buffers)
        std::fill(part_hits.begin(), part_hits.end(), 0);
        int hits = 0;
        for (int s = 0; s < cfg.samples_per_pixel; ++s) {
          SampleStream rng(frame_number, x, y, s);
          // The film position from the reconstruction filter around the pixel's centre
          // (pixel_filter.h): its weight is 1, in this pixel only.
          const float fx = filter_.sample(rng.next()), fy = filter_.sample(rng.next());
          float lens_u = 0.5f, lens_v = 0.5f;  // a pinhole draws no lens sample
          if (thin_lens) lens_u = rng.next(), lens_v = rng.next();
          // The sample's moment in the shutter, from its own dimension (a still frame draws none,
          // so its numbers are those of the renderer before motion blur).
          const float time = motion ? rng.next() : 0.0f;
          const Ray ray = v.camera.generate(static_cast<float>(x) + 0.5f + fx, static_cast<float>(y) + 0.5f + fy,
                                            cfg.width, cfg.height, lens_u, lens_v);
          const SampleResult r = trace(v, tangents, cfg, ray, rng, time);
          // Guard against NaN/inf from degenerate geometry: drop the sample's radiance.
          if (finite(r.diffuse) && finite(r.specular) && finite(r.subsurface) && finite(r.emission)) {
            diffuse += r.diffuse;
            specular += r.specular;
            subsurface += r.subsurface;
            emitted += r.emission;
            if (s % 2 == 0) even += r.diffuse + r.specular + r.subsurface + r.emission;
          }
          if (finite(r.background)) background += r.background;
          if (r.material >= 0) {
            ++hits;
            ++part_hits[r.material];
            albedo += r.albedo;
            normal += r.normal;
          }
        }
        diffuse *= inv_spp;
        specular *= inv_spp;
        subsurface *= inv_spp;
        emitted *= inv_spp;
        store(out.diffuse, i, diffuse);
        store(out.specular, i, specular);
        store(out.subsurface, i, subsurface);
        if (emission) store(out.emission, i, emitted);
        store(out.beauty, i, diffuse + specular + subsurface + emitted);
        store(out.background, i, background * inv_spp);
        if (cfg.half_buffers) store(out.beauty_even, i, even / static_cast<float>((cfg.samples_per_pixel + 1) / 2));
        out.alpha[i] = static_cast<float>(hits) * inv_spp;
        for (std::size_t p = 0; p < parts; ++p)
          out.part_coverage[i * parts + p] = static_cast<float>(part_hits[p]) * inv_spp;
        if (hits > 0) {
          albedo /= static_cast<float>(hits);
          const float nl = normal.length();
          if (nl > 0.0f) normal /= nl;
        }
        store(out.albedo, i, albedo);
        store(out.normal, i, normal);
        const Ray centre = v.camera.generate(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f,
                                             cfg.width, cfg.height);
        // At the shutter's middle, the frame's own moment (open and close are centred on it).
        const auto h = v.embree->intersect(centre.origin, centre.direction, 0.0f,
                                           std::numeric_limits<float>::infinity(), false, motion ? 0.5f : 0.0f);
        out.depth[i] = h && !v.materials[v.topology->triangle_material[h->prim_id]].scenery ? h->t : kEmptyDepth;
      }
    }
  });
}

}  // namespace mien::render
