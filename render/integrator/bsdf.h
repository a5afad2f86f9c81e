#pragma once
// Surface BSDF: GGX microfacet specular (separable Smith G = G1(wo)·G1(wi), Schlick Fresnel)
// over a Fresnel-coupled diffuse base (Shirley et al. 1997, "A practitioners' assessment of
// light reflection models"):
//   f_d = 21/(20π) · (1 - F0) · albedo · (1 - (1 - n·wi)^5) · (1 - (1 - n·wo)^5)
// It is reciprocal and its directional albedo is exactly albedo·(1 - F(n·wo)) (albedo·(1 - F0)
// at normal incidence), so diffuse + specular never reflect more than arrives. (A constant
// (1 - F0) diffuse weight reflected up to 1.6x the incident energy at grazing angles.)
// Reflection only. All vectors are world space, unit length; n is the shading normal on the
// side of wo. alpha = max(roughness^2, 1e-3).
//
// The specular may have a second, sharper GGX lobe (Material::specular_lobe_2_*): the two are
// mixed by weight under one Fresnel term, each with its own Smith masking. For a material with
// subsurface scattering the diffuse base is replaced by a subsurface lobe: sampling it returns
// `subsurface` with the smooth boundary's transmission 1 - F(n·wo) (the same directional
// albedo as the diffuse base it replaces, before the medium's own albedo), and the integrator
// continues with a random walk (subsurface.h); eval and pdf then hold the specular alone.
// A `lambertian` material is albedo/pi alone: no specular lobe, every sample cosine-weighted.
// A metallic material (glTF's metallic-roughness, Material::metallic) mixes this dielectric,
// weight 1 - metallic, with a conductor whose Schlick Fresnel starts at the base colour: Schlick
// is linear in F0, so the mix is one specular with F0 = lerp(specular_f0, albedo, metallic) per
// channel over the diffuse base of albedo (1 - metallic) (glTF 2.0, Appendix B).
#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>

#include "render/scene/material.h"

namespace mien::render {

inline constexpr float kPi = 3.14159265358979323846f;

// A BSDF value split by lobe, so the integrator can write the diffuse and specular AOVs.
struct BsdfValue {
  Imath::V3f diffuse{0.0f};
  Imath::V3f specular{0.0f};
  Imath::V3f sum() const { return diffuse + specular; }
};

struct BsdfSample {
  Imath::V3f wi;
  Imath::V3f f;  // BSDF value (f_lobes.sum())
  BsdfValue f_lobes;
  float pdf = 0.0f;  // solid-angle pdf of the combined strategy
  // The subsurface lobe was picked: `pdf` is its discrete probability, `f` the boundary's
  // transmission, `wi` unset (the integrator goes on from the walk's exit).
  bool subsurface = false;
};

// Tangents t, bt completing the unit n to an orthonormal basis (Duff et al. 2017).
inline void orthonormal_basis(const Imath::V3f& n, Imath::V3f& t, Imath::V3f& bt) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  t = Imath::V3f(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  bt = Imath::V3f(b, sign + n.y * n.y * a, -n.y);
}

// A cosine-weighted direction about +z (pdf cos / pi) from two uniform numbers.
inline Imath::V3f cosine_hemisphere(float u1, float u2) {
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1))};
}

class SurfaceBsdf {
 public:
  SurfaceBsdf(const Material& m, const Imath::V3f& n, const Imath::V3f& wo)
      : albedo_(m.base_color * (1.0f - m.metallic)), f0_(m.specular_f0), lambertian_(m.lambertian), n_(n), wo_(wo),
        subsurface_(m.has_subsurface()) {
    metallic_ = m.metallic > 0.0f;
    f0_rgb_ = Imath::V3f(f0_) * (1.0f - m.metallic) + m.base_color * m.metallic;
    alpha_ = std::max(m.roughness * m.roughness, 1e-3f);
    alpha_2_ = std::max(m.specular_lobe_2_roughness * m.specular_lobe_2_roughness, 1e-3f);
    weight_2_ = m.specular_lobe_2_weight;
    const float no = std::max(n.dot(wo), 0.0f);
    // A metal's lobe is picked by its Fresnel's luminance.
    const float spec_weight =
        metallic_ ? schlick(no, f0_rgb_.x * 0.2126f + f0_rgb_.y * 0.7152f + f0_rgb_.z * 0.0722f) : fresnel(no);
    // Lobe selection by directional albedo: Fresnel for the specular lobe, the diffuse base's
    // exact albedo·(1 - F(n·wo)) for the diffuse one.
    const float diff_weight =
        (1.0f - spec_weight) * (albedo_.x * 0.2126f + albedo_.y * 0.7152f + albedo_.z * 0.0722f);
    p_spec_ = lambertian_ ? 0.0f
                          : std::clamp(spec_weight / std::max(spec_weight + diff_weight, 1e-6f), 0.1f, 0.9f);
    orthonormal_basis(n, t_, bt_);
  }

  Imath::V3f eval(const Imath::V3f& wi) const { return eval_lobes(wi).sum(); }

  // The smooth boundary's transmission into a subsurface medium, 1 - F(n·wo).
  float subsurface_transmission() const { return 1.0f - fresnel(std::max(n_.dot(wo_), 0.0f)); }

  BsdfValue eval_lobes(const Imath::V3f& wi) const {
    const float ni = n_.dot(wi), no = n_.dot(wo_);
    if (ni <= 0.0f || no <= 0.0f) return {};
    if (lambertian_) return {albedo_ / kPi, Imath::V3f(0.0f)};
    const Imath::V3f h = (wi + wo_).normalized();
    const float nh = std::max(n_.dot(h), 0.0f);
    float lobes = ggx_d(nh, alpha_) * smith_g1(no, alpha_) * smith_g1(ni, alpha_);
    if (weight_2_ > 0.0f)
      lobes = (1.0f - weight_2_) * lobes +
              weight_2_ * ggx_d(nh, alpha_2_) * smith_g1(no, alpha_2_) * smith_g1(ni, alpha_2_);
    const float oh = std::max(wo_.dot(h), 0.0f);
    const Imath::V3f spec =
        metallic_ ? Imath::V3f(schlick(oh, f0_rgb_.x), schlick(oh, f0_rgb_.y), schlick(oh, f0_rgb_.z)) * (lobes / (4.0f * ni * no))
                  : Imath::V3f(lobes * fresnel(oh) / (4.0f * ni * no));
    return {subsurface_ ? Imath::V3f(0.0f) : albedo_ * diffuse_scale(ni, no), spec};
  }

  float pdf(const Imath::V3f& wi) const {
    const float ni = n_.dot(wi);
    if (ni <= 0.0f || n_.dot(wo_) <= 0.0f) return 0.0f;
    const Imath::V3f h = (wi + wo_).normalized();
    const float nh = std::max(n_.dot(h), 0.0f);
    const float oh = std::max(wo_.dot(h), 1e-6f);
    float d = ggx_d(nh, alpha_);
    if (weight_2_ > 0.0f) d = (1.0f - weight_2_) * d + weight_2_ * ggx_d(nh, alpha_2_);
    const float spec = p_spec_ * d * nh / (4.0f * oh);
    return subsurface_ ? spec : spec + (1.0f - p_spec_) * ni / kPi;
  }

  // u0 picks the lobe, (u1, u2) the direction. Returns pdf 0 when the sample is invalid.
  BsdfSample sample(float u0, float u1, float u2) const {
    BsdfSample s;
    const float no = n_.dot(wo_);
    if (no <= 0.0f) return s;
    if (u0 >= p_spec_ && subsurface_) {
      s.subsurface = true;
      s.pdf = 1.0f - p_spec_;
      s.f = Imath::V3f(subsurface_transmission());
      return s;
    }
    if (u0 < p_spec_) {
      // The rest of u0 picks one of the two specular lobes.
      const float alpha = u0 < p_spec_ * weight_2_ ? alpha_2_ : alpha_;
      const float tan2 = alpha * alpha * u1 / std::max(1.0f - u1, 1e-7f);
      const float cos_t = 1.0f / std::sqrt(1.0f + tan2);
      const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
      const float phi = 2.0f * kPi * u2;
      const Imath::V3f h = to_world(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
      s.wi = h * (2.0f * wo_.dot(h)) - wo_;
    } else {
      const Imath::V3f c = cosine_hemisphere(u1, u2);
      s.wi = to_world(c.x, c.y, c.z);
    }
    s.wi.normalize();
    s.pdf = pdf(s.wi);
    if (s.pdf > 0.0f) {
      s.f_lobes = eval_lobes(s.wi);
      s.f = s.f_lobes.sum();
    }
    return s;
  }

 private:
  Imath::V3f to_world(float x, float y, float z) const { return t_ * x + bt_ * y + n_ * z; }
  float fresnel(float cos_theta) const { return schlick(cos_theta, f0_); }
  static float schlick(float cos_theta, float f0) {
    const float m = 1.0f - cos_theta;
    const float m2 = m * m;
    return f0 + (1.0f - f0) * m2 * m2 * m;
  }
  // Shirley et al. 1997 diffuse factor (without albedo): (1 - F(ni)) (1 - F(no)) / (1 - F0),
  // scaled by 21/20 so the directional albedo at normal incidence is (1 - F0).
  float diffuse_scale(float ni, float no) const {
    const auto one_minus_schlick = [](float c) {
      const float m = 1.0f - c;
      const float m2 = m * m;
      return 1.0f - m2 * m2 * m;
    };
    return (21.0f / (20.0f * kPi)) * (1.0f - f0_) * one_minus_schlick(ni) * one_minus_schlick(no);
  }
  static float ggx_d(float nh, float alpha) {
    const float a2 = alpha * alpha;
    const float d = nh * nh * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * d * d);
  }
  static float smith_g1(float c, float alpha) {
    const float a2 = alpha * alpha;
    return 2.0f * c / (c + std::sqrt(a2 + (1.0f - a2) * c * c));
  }

  Imath::V3f albedo_;  // the diffuse base's: base_color (1 - metallic)
  float f0_;           // the dielectric's
  bool metallic_ = false;
  Imath::V3f f0_rgb_;  // lerp(f0_, base_color, metallic)
  bool lambertian_;
  Imath::V3f n_, wo_, t_, bt_;
  bool subsurface_ = false;
  float alpha_ = 0.25f;
  float alpha_2_ = 0.09f;
  float weight_2_ = 0.0f;
  float p_spec_ = 0.5f;
};

}  // namespace mien::render
