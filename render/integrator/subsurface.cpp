#include "render/integrator/subsurface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <limits>

namespace mien::render {

namespace {

using Imath::V3f;

V3f exp_of(const V3f& v) { return {std::exp(v.x), std::exp(v.y), std::exp(v.z)}; }
V3f mul(const V3f& a, const V3f& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

// semi_infinite_reflectance at s = sqrt(1 - albedo) = j / kTableSteps, j = 0..kTableSteps:
// R is smooth and monotone in s (R ~ 1 - 2.9 s near the white end), so linear interpolation in
// s inverts it to ~1e-5 with 256 steps.
constexpr int kTableSteps = 256;

// Throughput below which a walk is rouletted (random_walk).
constexpr float kRouletteWeight = 0.2f;

// How far past another part's surface a walk that crosses it starts its next flight, relative
// to the coordinates' magnitude: a few float ulps beyond the hit (1e-5 of the ICT head's
// 0.1 m is a micrometre, far below any mean free path).
constexpr float kCrossingNudge = 1e-5f;

const std::array<double, kTableSteps + 1>& reflectance_table() {
  static const std::array<double, kTableSteps + 1> table = [] {
    std::array<double, kTableSteps + 1> t{};
    for (int j = 0; j <= kTableSteps; ++j) {
      const double s = static_cast<double>(j) / kTableSteps;
      t[j] = semi_infinite_reflectance(1.0 - s * s);
    }
    return t;
  }();
  return table;
}

}  // namespace

double semi_infinite_reflectance(double albedo) {
  if (albedo >= 1.0) return 1.0;
  if (albedo <= 0.0) return 0.0;
  // Midpoint rule: the integrand is smooth except for a logarithmic dip of width ~sqrt(3(1-albedo))
  // at theta = 0, which 2048 nodes resolve down to 1 - albedo ~ 1e-5 (and an error in H there is
  // multiplied by sqrt(1 - albedo) in R).
  constexpr int kNodes = 2048;
  const double h = 0.5 * std::numbers::pi / kNodes;
  double integral = 0.0;
  for (int i = 0; i < kNodes; ++i) {
    const double theta = (i + 0.5) * h;
    integral += std::log(1.0 - albedo * theta / std::tan(theta));
  }
  const double h1 = std::exp(-integral * h / std::numbers::pi);
  return 1.0 - h1 * std::sqrt(1.0 - albedo);
}

float single_scattering_albedo_for(float reflectance) {
  const auto& table = reflectance_table();
  const double r = std::clamp(static_cast<double>(reflectance), 0.0, 1.0);
  // table is decreasing in j: find the first step whose reflectance is <= r.
  const auto it = std::lower_bound(table.begin(), table.end(), r, std::greater<double>());
  if (it == table.begin()) return 1.0f;
  const int j = static_cast<int>(it - table.begin());
  const double f = (table[j - 1] - r) / (table[j - 1] - table[j]);
  const double s = (j - 1 + f) / kTableSteps;
  return static_cast<float>(1.0 - s * s);
}

SubsurfaceMedium subsurface_medium(const V3f& albedo, const V3f& mean_free_path) {
  SubsurfaceMedium m;
  for (int c = 0; c < 3; ++c) {
    m.single_scattering_albedo[c] = single_scattering_albedo_for(albedo[c]);
    m.extinction[c] = 1.0f / mean_free_path[c];
  }
  return m;
}

float ior_from_f0(float f0) {
  // F0 up to 0.9 (n = 37): far past any dielectric; keeps n finite.
  const float s = std::sqrt(std::clamp(f0, 0.0f, 0.9f));
  return (1.0f + s) / (1.0f - s);
}

V3f refract_into(const V3f& wo, const V3f& n, float ior) {
  const float eta = 1.0f / ior;
  const float cos_i = std::clamp(n.dot(wo), 0.0f, 1.0f);
  const float sin2_t = eta * eta * (1.0f - cos_i * cos_i);
  const float cos_t = std::sqrt(std::max(0.0f, 1.0f - sin2_t));
  return (-wo * eta + n * (eta * cos_i - cos_t)).normalized();
}

std::optional<WalkExit> random_walk(const EmbreeScene& scene, const V3f& origin, const V3f& direction,
                                    const SubsurfaceMedium& medium, SampleStream& rng, float time,
                                    const WalkBoundary* own) {
  const V3f& sigma = medium.extinction;
  V3f x = origin, d = direction, beta(1.0f);
  for (int step = 0; step < kMaxWalkSteps; ++step) {
    // The channel whose extinction draws this flight, in proportion to its throughput; the
    // flight's pdf is then the mixture over the channels (one-sample MIS, balance heuristic).
    const float total = beta.x + beta.y + beta.z;
    if (!(total > 0.0f)) return std::nullopt;
    const V3f p = beta / total;
    const float uc = rng.next();
    const int c = uc < p.x ? 0 : (uc < p.x + p.y ? 1 : 2);
    const float t = -std::log(1.0f - rng.next()) / sigma[c];
    // Only a surface within the flight matters, so the ray ends at it: a flight is about a mean
    // free path (a millimetre in skin) and a ray to the nearest surface whatever its distance
    // would cross the head. An open mesh (the ICT head ends at the shoulders) has directions
    // from inside that meet no surface: the medium then goes on without a boundary that way.
    const auto hit = scene.intersect(x, d, 0.0f, t, false, time);
    if (hit) {  // reaches the surface: leaves with the transmittance over the pdf
      const float boundary = hit->t;
      const V3f tr = exp_of(-sigma * boundary);
      const float pdf = p.dot(tr);
      if (!(pdf > 0.0f)) return std::nullopt;
      beta = mul(beta, tr) / pdf;
      if (own && own->triangle_material[hit->prim_id] != own->material) {
        // Another part's surface inside this one's medium: the flight goes on past it (free
        // flights are memoryless, so a new one from the crossing is the same walk), just beyond
        // it so that the crossing is not met again.
        x += d * (hit->t + kCrossingNudge * (1.0f + std::max({std::abs(x.x), std::abs(x.y), std::abs(x.z)})));
        continue;
      }
      return WalkExit{*hit, d, beta};
    }
    const V3f tr = exp_of(-sigma * t);
    const float pdf = p.dot(mul(sigma, tr));
    if (!(pdf > 0.0f)) return std::nullopt;
    beta = mul(beta, mul(medium.single_scattering_albedo, mul(sigma, tr))) / pdf;
    x += d * t;
    // Isotropic scattering: a uniform direction on the sphere.
    const float z = 1.0f - 2.0f * rng.next();
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPi * rng.next();
    d = V3f(r * std::cos(phi), r * std::sin(phi), z);
    // Russian roulette once the largest channel has fallen below kRouletteWeight: a walk
    // mostly absorbed ends early, unbiased. Above it the walk goes on with its weight, so
    // light leaves with smoothly graded colour rather than as all-or-nothing samples (rouletting
    // from weight 1 made 16-spp skin visibly grainier, each sample a random colour).
    const float m = std::max({beta.x, beta.y, beta.z});
    if (m < kRouletteWeight) {
      const float survive = m / kRouletteWeight;
      if (rng.next() >= survive) return std::nullopt;
      beta /= survive;
    }
  }
  return std::nullopt;
}

ExitLobe::ExitLobe(const V3f& n) : n_(n) { orthonormal_basis(n, t_, bt_); }

BsdfValue ExitLobe::eval_lobes(const V3f& wi) const {
  return n_.dot(wi) > 0.0f ? BsdfValue{V3f(1.0f / kPi), V3f(0.0f)} : BsdfValue{};
}

float ExitLobe::pdf(const V3f& wi) const { return std::max(n_.dot(wi), 0.0f) / kPi; }

V3f ExitLobe::sample(float u1, float u2) const {
  const V3f c = cosine_hemisphere(u1, u2);
  return (t_ * c.x + bt_ * c.y + n_ * c.z).normalized();
}

}  // namespace mien::render
