#pragma once
// Subsurface scattering by a random walk inside the closed surface (Chiang, Kutz & Burley 2016,
// "Practical and Controllable Subsurface Scattering for Production Path Tracing"; the same
// scheme as Cycles' random walk):
//   - light enters through the smooth dielectric boundary (refracted with the index of the
//     material's specular F0; SurfaceBsdf weights the entry by 1 - F(n·wo)),
//   - walks inside the mesh: free-flight distances from the extinction of one colour channel
//     picked by the path's throughput, and the one-sample MIS weight over the three channels
//     (the "chromatic" walk), so each channel keeps its own mean free path without bias;
//     scattering is isotropic (the reduced coefficients of the similarity relation stand in
//     for skin's forward scattering),
//   - and leaves where it next meets the surface, through a Lambertian exit lobe (an
//     index-matched boundary on the way out).
// The medium is homogeneous per hit (the entry point's albedo and mean free path). Any surface
// the walk meets is the exit, whatever its material (eyes, teeth): Mien's parts are not
// separate closed volumes. In an open mesh a flight that meets no surface scatters on as if the
// medium went on (a walk that left through the hole then ends by roulette or kMaxWalkSteps).
#include <Imath/ImathVec.h>

#include <optional>
#include <span>

#include "render/integrator/bsdf.h"
#include "render/integrator/sampler.h"
#include "render/scene/embree_scene.h"

namespace mien::render {

// Scattering steps a walk may take. Russian roulette on the throughput ends walks in an
// absorbing medium long before (skin's reddest channel, single-scattering albedo ~0.96, keeps
// 2e-5 of its weight after 256 steps); the bound only caps the cost of a walk in a near-white
// medium, where dropping the walk loses its light. Cycles uses the same bound.
inline constexpr int kMaxWalkSteps = 256;

// Per colour channel: extinction (1 / scene unit) and single-scattering albedo.
struct SubsurfaceMedium {
  Imath::V3f extinction{1.0f};
  Imath::V3f single_scattering_albedo{0.0f};
};

// Reflectance of a semi-infinite, index-matched, isotropically scattering medium lit at normal
// incidence: R = 1 - H(1) sqrt(1 - albedo) (Chandrasekhar 1960, Radiative Transfer, the plane
// albedo for isotropic scattering), with Chandrasekhar's closed form for the H-function,
// ln H(1) = -(1/pi) \int_0^{pi/2} ln(1 - albedo theta cot theta) dtheta.
double semi_infinite_reflectance(double single_scattering_albedo);

// The single-scattering albedo whose semi-infinite medium reflects `reflectance` (the inverse of
// semi_infinite_reflectance, from a table built once; exact 1 at 1 and 0 at 0). A flat patch
// of a subsurface material then reflects its base_color as the diffuse base does (before the
// boundary's Fresnel), so the preview's diffuse stand-in and the film's walk agree in colour.
float single_scattering_albedo_for(float reflectance);

// The medium of a surface with multiple-scattering albedo `albedo` (the material's base_color)
// and mean free path 1/extinction `mean_free_path` (scene units) per channel.
SubsurfaceMedium subsurface_medium(const Imath::V3f& albedo, const Imath::V3f& mean_free_path);

// Index of refraction from a dielectric's normal-incidence reflectance,
// F0 = ((n - 1) / (n + 1))^2 (skin's 0.028 is n = 1.4).
float ior_from_f0(float f0);

// Direction into the surface of light leaving along `wo` (both unit, n on wo's side) through a
// smooth boundary of relative index `ior` (inside over outside; >= 1: no total reflection).
Imath::V3f refract_into(const Imath::V3f& wo, const Imath::V3f& n, float ior);

struct WalkExit {
  SurfaceHit hit;           // where the walk meets the surface
  Imath::V3f direction;     // the walk's direction there (out of the medium)
  Imath::V3f weight{0.0f};  // the walk's throughput per channel
};

// Which surfaces end a walk. By default any; a closed part that another part's surface runs
// through (the ICT kit's gums pass through the roots of its teeth) gives its own material, and
// its walks pass through every other material's triangles as if they were not there.
struct WalkBoundary {
  std::span<const int> triangle_material;  // per triangle (MeshTopology::triangle_material)
  int material = -1;                       // the one whose triangles end the walk
};

// Walks from `origin` (just inside the surface) along `direction` until the walk meets the
// surface (one of `own`'s material's triangles, when given). nullopt when it is absorbed
// (roulette) or reaches kMaxWalkSteps. Draws its random numbers from `rng` (deterministic per camera sample).
// `time`: the camera sample's moment in the shutter (EmbreeScene::intersect).
std::optional<WalkExit> random_walk(const EmbreeScene& scene, const Imath::V3f& origin,
                                    const Imath::V3f& direction, const SubsurfaceMedium& medium,
                                    SampleStream& rng, float time = 0.0f, const WalkBoundary* own = nullptr);

// The Lambertian lobe through which a walk leaves the surface (albedo 1: the walk's weight
// carries the colour). n is the shading normal on the outside.
class ExitLobe {
 public:
  explicit ExitLobe(const Imath::V3f& n);
  BsdfValue eval_lobes(const Imath::V3f& wi) const;  // 1/pi below the horizon's zero
  float pdf(const Imath::V3f& wi) const;             // cos / pi
  Imath::V3f sample(float u1, float u2) const;       // cosine-weighted, f cos / pdf = 1

 private:
  Imath::V3f n_, t_, bt_;
};

}  // namespace mien::render
