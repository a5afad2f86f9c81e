#include "anim/face/builders/skin_maps.h"

#include "anim/face/builders/ict_head.h"
#include "base/data_path.h"
#include "base/input_error.h"
#include "base/read_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace mien::anim {
namespace {

// Passes of the border fill: each reaches one texel further from a painted one. Four reach past
// a 2x2 filter at the finest level and half a texel of the next two mip levels.
constexpr int kFillPasses = 4;

struct Spot {
  Imath::V3f centre{0.0f};
  float radius = 0, strength = 0;
  Imath::V3f albedo{0.0f};
  float roughness = 0;
};

struct Look {
  Imath::V3f albedo{0.0f};
  float roughness = 0;
};

Look material_look(const nlohmann::json& materials, const char* name) {
  const auto& m = materials.at("materials").at(name);
  const auto& c = m.at("base_color");
  return {Imath::V3f(c.at(0).get<float>(), c.at(1).get<float>(), c.at(2).get<float>()), m.at("roughness").get<float>()};
}

Imath::V3f vec3(const nlohmann::json& j) { return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()}; }

// Distance from p to the closed polygon's boundary.
float distance_to_contour(const std::vector<Imath::V2f>& contour, const Imath::V2f& p) {
  float best = 1e30f;
  for (std::size_t i = 0; i < contour.size(); ++i) {
    const Imath::V2f a = contour[i], b = contour[(i + 1) % contour.size()];
    const Imath::V2f ab = b - a;
    const float t = std::clamp((p - a).dot(ab) / std::max(ab.length2(), 1e-20f), 0.0f, 1.0f);
    best = std::min(best, (a + ab * t - p).length());
  }
  return best;
}

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

}  // namespace

std::filesystem::path default_skin_map_rules() { return data_path("looks/skin_maps.json"); }

SkinMaps paint_skin_maps(const Character& c, const Landmarks68& landmarks, const std::filesystem::path& rules_file,
                         const std::filesystem::path& materials_file) {
  if (c.triangle_uvs.size() != c.triangles.size())
    throw InputError(rules_file.string(), 0, "the character has no texture coordinates to paint in");
  const nlohmann::json rules = read_json(rules_file, "skin map rules");
  const nlohmann::json materials = read_json(materials_file, "material file");
  SkinMaps maps;
  Look skin, lips;
  float border = 0;
  std::vector<Spot> spots;
  const float unit = 0.5f * (c.positions[landmarks[45]] - c.positions[landmarks[36]]).length();
  try {
    skin = material_look(materials, "skin");
    lips = material_look(materials, "lips");
    maps.width = rules.at("size").at(0).get<int>();
    maps.height = rules.at("size").at(1).get<int>();
    maps.tiles = rules.at("tiles").get<int>();
    border = rules.at("lips").at("border_mm").get<float>() * 1e-3f;  // the character is in metres
    for (const auto& s : rules.at("spots")) {
      Spot spot;
      float total = 0;
      for (const auto& [index, weight] : s.at("landmarks").items()) {
        const int l = std::stoi(index);
        if (l < 0 || l >= 68) throw InputError(rules_file.string(), 0, "spots: landmark " + index + " is not 0-67");
        spot.centre += c.positions[landmarks[l]] * weight.get<float>();
        total += weight.get<float>();
      }
      if (!(total > 0)) throw InputError(rules_file.string(), 0, "spots: a spot's landmark weights must add up to more than 0");
      spot.centre /= total;
      spot.centre.x += s.at("offset").at(0).get<float>() * unit;
      spot.centre.y += s.at("offset").at(1).get<float>() * unit;
      spot.radius = s.at("radius").get<float>() * unit;
      spot.strength = s.at("strength").get<float>();
      spot.albedo = vec3(s.at("albedo"));
      spot.roughness = s.at("roughness").get<float>();
      spots.push_back(spot);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(rules_file.string(), 0, e.what());
  } catch (const std::invalid_argument&) {
    throw InputError(rules_file.string(), 0, "spots: a landmark index is not a number");
  }
  if (maps.width < 8 || maps.height < 8 || maps.tiles < 1)
    throw InputError(rules_file.string(), 0, "size must be at least 8x8 and tiles at least 1");
  const std::vector<Imath::V2f> lip_contour = outer_lip_contour(c.positions, landmarks);
  // The lips' front: the contour is a frontal outline, so only skin in front of the mouth corners'
  // depth less a centimetre (the lips' own depth) is inside it, not the back of the head.
  const float lip_depth = std::min(c.positions[landmarks[48]].z, c.positions[landmarks[54]].z) - 0.01f;

  const auto look_at = [&](const Imath::V3f& p) {
    Look out = skin;
    const Imath::V2f q(p.x, p.y);
    if (p.z > lip_depth) {
      const float d = distance_to_contour(lip_contour, q) * (inside_polygon(lip_contour, q) ? 1.0f : -1.0f);
      const float w = smoothstep(d / border + 0.5f);
      out.albedo = out.albedo * (1.0f - w) + lips.albedo * w;
      out.roughness = out.roughness * (1.0f - w) + lips.roughness * w;
    }
    for (const Spot& s : spots) {
      const float w = s.strength * std::exp(-(p - s.centre).length2() / (s.radius * s.radius));
      out.albedo = out.albedo * (1.0f - w) + s.albedo * w;
      out.roughness = out.roughness * (1.0f - w) + s.roughness * w;
    }
    return out;
  };

  const std::size_t texels = static_cast<std::size_t>(maps.width) * static_cast<std::size_t>(maps.height);
  maps.albedo.assign(3 * texels, 0.0f);
  maps.roughness.assign(texels, 0.0f);
  std::vector<unsigned char> painted(texels, 0);
  const auto put = [&](std::size_t i, const Look& l) {
    for (int k = 0; k < 3; ++k) maps.albedo[3 * i + k] = l.albedo[k];
    maps.roughness[i] = l.roughness;
  };
  const float sx = static_cast<float>(maps.width) / static_cast<float>(maps.tiles), sy = static_cast<float>(maps.height);
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    const std::string& m = c.materials[c.triangle_material[t]];
    if (m != "skin" && m != "lips") continue;
    std::array<Imath::V2f, 3> px;
    for (int k = 0; k < 3; ++k) {
      const Imath::V2f uv = c.uvs[c.triangle_uvs[t][k]];
      px[k] = Imath::V2f(uv.x * sx, uv.y * sy);
    }
    const float area = (px[1] - px[0]).cross(px[2] - px[0]);
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({px[0].x, px[1].x, px[2].x}))));
    const int x1 = std::min(maps.width - 1, static_cast<int>(std::ceil(std::max({px[0].x, px[1].x, px[2].x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({px[0].y, px[1].y, px[2].y}))));
    const int y1 = std::min(maps.height - 1, static_cast<int>(std::ceil(std::max({px[0].y, px[1].y, px[2].y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Imath::V2f q(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
        const float b1 = (q - px[0]).cross(px[2] - px[0]) / area;
        const float b2 = (px[1] - px[0]).cross(q - px[0]) / area;
        const float b0 = 1.0f - b1 - b2;
        if (b0 < -1e-4f || b1 < -1e-4f || b2 < -1e-4f) continue;
        const auto& tri = c.triangles[t];
        const Imath::V3f p = c.positions[tri[0]] * b0 + c.positions[tri[1]] * b1 + c.positions[tri[2]] * b2;
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(maps.width) + static_cast<std::size_t>(x);
        put(i, look_at(p));
        painted[i] = 1;
      }
  }
  // The border fill: an unpainted texel takes the mean of its painted neighbours.
  for (int pass = 0; pass < kFillPasses; ++pass) {
    std::vector<unsigned char> next = painted;
    for (int y = 0; y < maps.height; ++y)
      for (int x = 0; x < maps.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(maps.width) + static_cast<std::size_t>(x);
        if (painted[i]) continue;
        Look sum{Imath::V3f(0.0f), 0.0f};
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= maps.width || ny >= maps.height) continue;
            const std::size_t j = static_cast<std::size_t>(ny) * static_cast<std::size_t>(maps.width) + static_cast<std::size_t>(nx);
            if (!painted[j]) continue;
            sum.albedo += Imath::V3f(maps.albedo[3 * j], maps.albedo[3 * j + 1], maps.albedo[3 * j + 2]);
            sum.roughness += maps.roughness[j];
            ++n;
          }
        if (n == 0) continue;
        put(i, {sum.albedo / static_cast<float>(n), sum.roughness / static_cast<float>(n)});
        next[i] = 1;
      }
    painted.swap(next);
  }
  for (std::size_t i = 0; i < texels; ++i)
    if (!painted[i]) put(i, skin);
  return maps;
}

}  // namespace mien::anim
