#include "anim/face/builders/lash_map.h"

#include "base/input_error.h"
#include "base/read_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>

namespace mien::anim {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kMetreToMm = 1000.0f;

// A strand's random numbers: SplitMix64 of (card, strand, draw), so the map is the same on
// every build.
float random01(std::uint64_t card, std::uint64_t strand, std::uint64_t draw) {
  std::uint64_t z = (card * 1000003u + strand) * 64u + draw + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<float>(z >> 40) / static_cast<float>(1ull << 24);
}

struct Lid {
  int per_card = 0;
  float length_min = 0, length_max = 0;  // fraction of the card's length
  float corner_length = 1;               // length factor at the lid's two ends (1 in the middle)
  float root_width_mm = 0, tip_width_mm = 0;
  float fan = 0;      // lateral lean at the tip per unit of (position along the lid - 1/2), times the length
  float curl_mm = 0;  // random sideways bow at mid-length, at most
};

Lid read_lid(const nlohmann::json& j) {
  Lid l;
  l.per_card = j.at("per_card").get<int>();
  l.length_min = j.at("length").at(0).get<float>();
  l.length_max = j.at("length").at(1).get<float>();
  l.corner_length = j.at("corner_length").get<float>();
  l.root_width_mm = j.at("root_width_mm").get<float>();
  l.tip_width_mm = j.at("tip_width_mm").get<float>();
  l.fan = j.at("fan").get<float>();
  l.curl_mm = j.at("curl_mm").get<float>();
  return l;
}

struct Card {
  float s0 = 1e30f, s1 = -1e30f, t0 = 1e30f, t1 = -1e30f;  // its UV rectangle
  float t_root = 0, t_tip = 0;
  float mm_per_s = 0, mm_per_t = 0;  // lengths on the card per unit of s and of t
  Imath::V3f centre{0.0f};
  bool upper = false;
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
  return i;
}

}  // namespace

LashMap paint_lash_map(const Character& c, const std::filesystem::path& rules_file, const std::filesystem::path& materials_file) {
  const nlohmann::json rules = read_json(rules_file, "skin map rules");
  const nlohmann::json materials = read_json(materials_file, "material file");
  LashMap map;
  Lid upper, lower;
  Imath::V3f colour(0.0f);
  try {
    const nlohmann::json& l = rules.at("lashes");
    map.tile = l.at("tile").get<int>();
    map.width = l.at("size").at(0).get<int>();
    map.height = l.at("size").at(1).get<int>();
    map.alpha_cutoff = l.at("alpha_cutoff").get<float>();
    upper = read_lid(l.at("upper"));
    lower = read_lid(l.at("lower"));
    const auto& b = materials.at("materials").at("lashes").at("base_color");
    colour = Imath::V3f(b.at(0).get<float>(), b.at(1).get<float>(), b.at(2).get<float>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(rules_file.string(), 0, e.what());
  }
  if (map.width < 8 || map.height < 8 || !(map.alpha_cutoff > 0.0f && map.alpha_cutoff <= 1.0f))
    throw InputError(rules_file.string(), 0, "lashes: size must be at least 8x8 and alpha_cutoff in (0, 1]");

  // The cards: the lash triangles' UV islands.
  const auto lash = std::find(c.materials.begin(), c.materials.end(), "lashes");
  if (lash == c.materials.end() || c.triangle_uvs.size() != c.triangles.size())
    throw InputError(rules_file.string(), 0, "lashes: the character has no lash cards with texture coordinates");
  const int lash_material = static_cast<int>(lash - c.materials.begin());
  std::vector<int> parent(c.uvs.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::size_t> triangles;
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    if (c.triangle_material[t] != lash_material) continue;
    triangles.push_back(t);
    const auto& uv = c.triangle_uvs[t];
    for (int k = 1; k < 3; ++k) parent[static_cast<std::size_t>(find_root(parent, uv[k]))] = find_root(parent, uv[0]);
  }
  std::map<int, Card> by_island;
  std::map<int, std::array<double, 4>> lengths;  // mm and UV length along s, then along t
  for (std::size_t t : triangles) {
    Card& card = by_island[find_root(parent, c.triangle_uvs[t][0])];
    auto& len = lengths[find_root(parent, c.triangle_uvs[t][0])];
    for (int k = 0; k < 3; ++k) {
      const Imath::V2f a = c.uvs[static_cast<std::size_t>(c.triangle_uvs[t][k])];
      const Imath::V2f b = c.uvs[static_cast<std::size_t>(c.triangle_uvs[t][(k + 1) % 3])];
      card.s0 = std::min(card.s0, a.x), card.s1 = std::max(card.s1, a.x);
      card.t0 = std::min(card.t0, a.y), card.t1 = std::max(card.t1, a.y);
      const float mm = (c.positions[static_cast<std::size_t>(c.triangles[t][k])] -
                        c.positions[static_cast<std::size_t>(c.triangles[t][(k + 1) % 3])]).length() * kMetreToMm;
      const float ds = std::abs(a.x - b.x), dt = std::abs(a.y - b.y);
      // Edges along one direction of the card's grid measure its scale in that direction.
      if (ds > 4.0f * dt) len[0] += mm, len[1] += ds;
      if (dt > 4.0f * ds) len[2] += mm, len[3] += dt;
    }
  }
  // Root: the end of the card's t range whose corners lie farther back (smaller z); the lashes
  // grow forwards out of the lid.
  for (auto& [island, card] : by_island) {
    double z_at_t0 = 0, z_at_t1 = 0;
    int n0 = 0, n1 = 0, n = 0;
    const float margin = 0.05f * (card.t1 - card.t0);
    for (std::size_t t : triangles) {
      if (find_root(parent, c.triangle_uvs[t][0]) != island) continue;
      for (int k = 0; k < 3; ++k) {
        const Imath::V3f& p = c.positions[static_cast<std::size_t>(c.triangles[t][k])];
        const float tv = c.uvs[static_cast<std::size_t>(c.triangle_uvs[t][k])].y;
        if (tv < card.t0 + margin) z_at_t0 += p.z, ++n0;
        if (tv > card.t1 - margin) z_at_t1 += p.z, ++n1;
        card.centre += p;
        ++n;
      }
    }
    card.centre /= static_cast<float>(n);
    const bool root_at_t0 = z_at_t0 / std::max(n0, 1) < z_at_t1 / std::max(n1, 1);
    card.t_root = root_at_t0 ? card.t0 : card.t1;
    card.t_tip = root_at_t0 ? card.t1 : card.t0;
    const auto& len = lengths[island];
    if (!(len[1] > 0 && len[3] > 0))
      throw InputError(rules_file.string(), 0, "lashes: a lash card is not a grid along its texture coordinates");
    card.mm_per_s = static_cast<float>(len[0] / len[1]);
    card.mm_per_t = static_cast<float>(len[2] / len[3]);
    if (card.s0 < static_cast<float>(map.tile) || card.s1 > static_cast<float>(map.tile + 1))
      throw InputError(rules_file.string(), 0, "lashes: a lash card lies outside UV tile " + std::to_string(map.tile));
  }
  // Upper or lower lid: above or below the mean of the cards on the same side of the face.
  for (auto& [island, card] : by_island) {
    float sum = 0;
    int n = 0;
    for (const auto& [other_island, other] : by_island)
      if ((other.centre.x > 0) == (card.centre.x > 0)) sum += other.centre.y, ++n;
    card.upper = card.centre.y > sum / static_cast<float>(n);
  }

  const std::size_t texels = static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height);
  map.rgba.assign(4 * texels, 0.0f);
  for (std::size_t i = 0; i < texels; ++i)
    for (int k = 0; k < 3; ++k) map.rgba[4 * i + static_cast<std::size_t>(k)] = colour[k];
  const float texel_s = 1.0f / static_cast<float>(map.width), texel_t = 1.0f / static_cast<float>(map.height);
  std::uint64_t card_number = 0;
  for (const auto& [island, card] : by_island) {
    const Lid& lid = card.upper ? upper : lower;
    for (int j = 0; j < lid.per_card; ++j) {
      // Where the strand grows along the lid (evenly spread, jittered by up to 0.4 of a gap),
      // how long it is, how it bows.
      const float a = std::clamp((static_cast<float>(j) + 0.5f + 0.8f * (random01(card_number, static_cast<std::uint64_t>(j), 0) - 0.5f)) /
                                     static_cast<float>(lid.per_card), 0.0f, 1.0f);
      const float along_lid = lid.corner_length + (1.0f - lid.corner_length) * std::sin(kPi * a);
      const float fraction = (lid.length_min + (lid.length_max - lid.length_min) * random01(card_number, static_cast<std::uint64_t>(j), 1)) * along_lid;
      const float length_t = (card.t_tip - card.t_root) * fraction;  // signed
      const float length_mm = std::abs(length_t) * card.mm_per_t;
      const float curl_mm = lid.curl_mm * (2.0f * random01(card_number, static_cast<std::uint64_t>(j), 2) - 1.0f);
      const float lean_mm = lid.fan * (a - 0.5f) * length_mm;
      const float s_root = card.s0 + (card.s1 - card.s0) * (0.02f + 0.96f * a);
      const int y_begin = std::max(0, static_cast<int>(std::floor(std::min(card.t_root, card.t_root + length_t) / texel_t)));
      const int y_end = std::min(map.height - 1, static_cast<int>(std::ceil(std::max(card.t_root, card.t_root + length_t) / texel_t)));
      for (int y = y_begin; y <= y_end; ++y) {
        const float tau = ((static_cast<float>(y) + 0.5f) * texel_t - card.t_root) / length_t;
        if (tau < 0.0f || tau > 1.0f) continue;
        // The centreline's sideways offset (mm) and its slope against the strand's length.
        const float offset = lean_mm * tau * tau + curl_mm * std::sin(kPi * tau);
        const float slope = (2.0f * lean_mm * tau + curl_mm * kPi * std::cos(kPi * tau)) / std::max(length_mm, 1e-6f);
        const float cos_lean = 1.0f / std::sqrt(1.0f + slope * slope);
        const float s_centre = s_root + offset / card.mm_per_s;
        const float half_mm = 0.5f * (lid.root_width_mm + (lid.tip_width_mm - lid.root_width_mm) * tau);
        const float texel_mm = texel_s * card.mm_per_s * cos_lean;  // a texel across the strand
        const float reach = (half_mm / cos_lean + 2.0f * texel_s * card.mm_per_s) / card.mm_per_s;
        const int x_begin = std::max(0, static_cast<int>(std::floor((s_centre - reach - map.tile) / texel_s)));
        const int x_end = std::min(map.width - 1, static_cast<int>(std::ceil((s_centre + reach - map.tile) / texel_s)));
        for (int x = x_begin; x <= x_end; ++x) {
          const float s = static_cast<float>(map.tile) + (static_cast<float>(x) + 0.5f) * texel_s;
          const float d_mm = std::abs(s - s_centre) * card.mm_per_s * cos_lean;
          // The strand's coverage of the texel, antialiased over one texel across it.
          const float coverage = std::clamp(0.5f + (half_mm - d_mm) / texel_mm, 0.0f, 1.0f);
          float& alpha = map.rgba[4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width) + static_cast<std::size_t>(x)) + 3];
          alpha = std::max(alpha, coverage);
        }
      }
    }
    ++card_number;
  }
  return map;
}

}  // namespace mien::anim
