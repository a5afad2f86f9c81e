#include "anim/face/default_character.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace mien::anim {
namespace {

using Imath::V2f;
using Imath::V3f;

constexpr float kCmToM = 0.01f;
constexpr float kPi = 3.14159265358979f;

enum Material { kSkin, kSclera, kIris, kPupil, kTeeth, kMouth };

V2f xy(const V3f& p) { return V2f(p.x, p.y); }

class Builder {
 public:
  explicit Builder(Character& c) : c_(c) {}
  int vertex(const V3f& p, bool deformable) {
    c_.positions.push_back(p);
    c_.deformable.push_back(deformable);
    return static_cast<int>(c_.positions.size()) - 1;
  }
  // Adds a triangle whose normal points away from `inside`; skips degenerate ones.
  void tri(int a, int b, int cc, int material, const V3f& inside) {
    const V3f& pa = c_.positions[a];
    const V3f n = (c_.positions[b] - pa).cross(c_.positions[cc] - pa);
    if (n.length() < 1e-12f) return;
    const V3f centroid = (pa + c_.positions[b] + c_.positions[cc]) / 3.0f;
    if (n.dot(centroid - inside) < 0) std::swap(b, cc);
    c_.triangles.push_back({a, b, cc});
    c_.triangle_material.push_back(material);
  }
  void quad(int a, int b, int cc, int d, int material, const V3f& inside) {
    tri(a, b, cc, material, inside);
    tri(a, cc, d, material, inside);
  }

 private:
  Character& c_;
};

void check_edge_loop(const Character& c, const std::vector<int>& loop, bool closed, const char* what) {
  std::set<std::pair<int, int>> edges;
  for (const auto& t : c.triangles)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  const std::size_t n = closed ? loop.size() : loop.size() - 1;
  for (std::size_t i = 0; i < n; ++i)
    if (!edges.count(std::minmax(loop[i], loop[(i + 1) % loop.size()])))
      throw std::runtime_error(std::string("face mesh: ") + what + " contour " + std::to_string(loop[i]) + "-" +
                               std::to_string(loop[(i + 1) % loop.size()]) + " is not a mesh edge");
}

// Removes skin triangles whose three vertices lie on `loop` and whose centroid is inside it.
int cut_opening(Character& c, const std::vector<int>& loop) {
  const std::set<int> on(loop.begin(), loop.end());
  std::vector<V2f> poly;
  for (int v : loop) poly.push_back(xy(c.positions[v]));
  std::vector<std::array<int, 3>> kept;
  std::vector<int> kept_m;
  int removed = 0;
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    const auto& tr = c.triangles[t];
    const bool all_on = on.count(tr[0]) && on.count(tr[1]) && on.count(tr[2]);
    const V2f centroid = (xy(c.positions[tr[0]]) + xy(c.positions[tr[1]]) + xy(c.positions[tr[2]])) / 3.0f;
    if (all_on && inside_polygon(poly, centroid)) { ++removed; continue; }
    kept.push_back(tr);
    kept_m.push_back(c.triangle_material[t]);
  }
  c.triangles = std::move(kept);
  c.triangle_material = std::move(kept_m);
  return removed;
}

// Sphere with its pole on +z; bands by angle from the forward axis.
void add_eyeball(Character& c, Builder& b, const V3f& centre, float radius) {
  const float th_pupil = std::asin(std::min(0.9f, 0.0018f / radius));
  const float th_iris = std::asin(std::min(0.95f, 0.0058f / radius));
  std::vector<float> rings = {0.5f * th_pupil, th_pupil, 0.5f * (th_pupil + th_iris), th_iris};
  const int sclera_rings = 14;
  for (int i = 1; i < sclera_rings; ++i) rings.push_back(th_iris + (kPi - th_iris) * i / sclera_rings);
  const int seg = 32;
  auto at = [&](float th, float ph) {
    return centre + radius * V3f(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  const int front = b.vertex(centre + V3f(0, 0, radius), false);
  std::vector<int> first;
  for (float th : rings) {
    first.push_back(static_cast<int>(c.positions.size()));
    for (int j = 0; j < seg; ++j) b.vertex(at(th, 2 * kPi * j / seg), false);
  }
  const int back = b.vertex(centre - V3f(0, 0, radius), false);
  auto band = [&](float th_hi) { return th_hi <= th_pupil + 1e-6f ? kPupil : th_hi <= th_iris + 1e-6f ? kIris : kSclera; };
  for (int j = 0; j < seg; ++j) b.tri(front, first[0] + j, first[0] + (j + 1) % seg, kPupil, centre);
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    const int m = band(rings[i + 1]);
    for (int j = 0; j < seg; ++j)
      b.quad(first[i] + j, first[i + 1] + j, first[i + 1] + (j + 1) % seg, first[i] + (j + 1) % seg, m, centre);
  }
  for (int j = 0; j < seg; ++j) b.tri(back, first.back() + (j + 1) % seg, first.back() + j, kSclera, centre);
}

// A closed curved slab following z = z0 - k x^2 for |x| <= half_width.
void add_teeth_row(Builder& b, float half_width, float z0, float k, float depth, float y_top, float y_bottom) {
  const int stations = 24;
  std::vector<std::array<int, 4>> st;  // front-top, front-bottom, back-bottom, back-top
  std::vector<V3f> mids;
  for (int i = 0; i <= stations; ++i) {
    const float x = -half_width + 2 * half_width * i / stations;
    const float z = z0 - k * x * x;
    V3f n(2 * k * x, 0, 1);  // outward normal of the arc in xz
    n.normalize();
    const V3f f(x, 0, z), bk = f - depth * n;
    st.push_back({b.vertex(V3f(f.x, y_top, f.z), false), b.vertex(V3f(f.x, y_bottom, f.z), false),
                  b.vertex(V3f(bk.x, y_bottom, bk.z), false), b.vertex(V3f(bk.x, y_top, bk.z), false)});
    mids.push_back(V3f(0.5f * (f.x + bk.x), 0.5f * (y_top + y_bottom), 0.5f * (f.z + bk.z)));
  }
  for (int i = 0; i < stations; ++i) {
    const V3f inside = 0.5f * (mids[i] + mids[i + 1]);
    for (int s = 0; s < 4; ++s)
      b.quad(st[i][s], st[i][(s + 1) % 4], st[i + 1][(s + 1) % 4], st[i + 1][s], kTeeth, inside);
  }
  const V3f in0 = mids[0] + 0.25f * (mids[1] - mids[0]), in1 = mids[stations] + 0.25f * (mids[stations - 1] - mids[stations]);
  b.quad(st[0][0], st[0][1], st[0][2], st[0][3], kTeeth, in0);
  b.quad(st[stations][0], st[stations][1], st[stations][2], st[stations][3], kTeeth, in1);
}

void add_ellipsoid(Character& c, Builder& b, const V3f& centre, const V3f& axes, int material) {
  const int rings = 12, seg = 32;
  const int top = b.vertex(centre + V3f(0, axes.y, 0), false);
  std::vector<int> first;
  for (int i = 1; i < rings; ++i) {
    const float th = kPi * i / rings;
    first.push_back(static_cast<int>(c.positions.size()));
    for (int j = 0; j < seg; ++j) {
      const float ph = 2 * kPi * j / seg;
      b.vertex(centre + V3f(axes.x * std::sin(th) * std::cos(ph), axes.y * std::cos(th), axes.z * std::sin(th) * std::sin(ph)), false);
    }
  }
  const int bottom = b.vertex(centre - V3f(0, axes.y, 0), false);
  for (int j = 0; j < seg; ++j) b.tri(top, first[0] + j, first[0] + (j + 1) % seg, material, centre);
  for (std::size_t i = 0; i + 1 < first.size(); ++i)
    for (int j = 0; j < seg; ++j)
      b.quad(first[i] + j, first[i + 1] + j, first[i + 1] + (j + 1) % seg, first[i] + (j + 1) % seg, material, centre);
  for (int j = 0; j < seg; ++j) b.tri(bottom, first.back() + j, first.back() + (j + 1) % seg, material, centre);
}

std::vector<int> band_auxiliary(const Character& c, const std::vector<std::string>& names, int skin_count,
                                float margin, float width) {
  std::vector<V2f> pts;
  std::set<int> kp;
  for (const auto& n : names) {
    pts.push_back(xy(c.positions[c.keypoints.at(n)]));
    kp.insert(c.keypoints.at(n));
  }
  for (const auto& [n, v] : c.keypoints) kp.insert(v);
  const auto hull = convex_hull_xy(pts);
  std::vector<int> aux;
  for (int v = 0; v < skin_count; ++v) {
    if (kp.count(v)) continue;
    const float outside = -hull_inside_distance(hull, xy(c.positions[v]));
    if (outside >= margin && outside <= margin + width) aux.push_back(v);
  }
  return aux;
}

float region_margin(const Character& c, const Character::Region& r) {
  const auto hull = region_hull(c, r);
  float m = 1e30f;
  for (const auto& k : r.keypoints) m = std::min(m, hull_inside_distance(hull, xy(c.positions[c.keypoints.at(k)])));
  return m;
}

}  // namespace

const std::vector<std::pair<std::string, int>>& default_keypoint_landmarks() {
  static const std::vector<std::pair<std::string, int>> k = {
      {"lip_upper_top", 0}, {"lip_upper_low", 13}, {"lip_upper_top_l", 269}, {"lip_upper_top_r", 39},
      {"lip_upper_low_l", 311}, {"lip_upper_low_r", 81}, {"lip_lower_top", 14}, {"lip_lower_bottom", 17},
      {"lip_lower_top_l", 402}, {"lip_lower_top_r", 178}, {"lip_lower_bottom_l", 405}, {"lip_lower_bottom_r", 181},
      {"mouth_corner_l", 291}, {"mouth_corner_r", 61}, {"chin", 175},
      {"eyelid_upper_l", 386}, {"eyelid_upper_r", 159}, {"eyelid_upper_l_in", 384}, {"eyelid_upper_l_out", 388},
      {"eyelid_upper_r_in", 157}, {"eyelid_upper_r_out", 161}, {"eyelid_lower_l", 374}, {"eyelid_lower_r", 145},
      {"eyelid_lower_l_in", 381}, {"eyelid_lower_l_out", 390}, {"eyelid_lower_r_in", 154}, {"eyelid_lower_r_out", 163},
      {"eye_corner_l_in", 362}, {"eye_corner_l_out", 263}, {"eye_corner_r_in", 133}, {"eye_corner_r_out", 33},
      {"brow_l_inner", 336}, {"brow_l_mid", 334}, {"brow_l_outer", 300},
      {"brow_r_inner", 107}, {"brow_r_mid", 105}, {"brow_r_outer", 70}};
  return k;
}

int count_parts_in_front_of_skin(const Character& c) {
  int count = 0;
  const float eps = 1e-5f;
  for (std::size_t v = 0; v < c.positions.size(); ++v) {
    if (c.deformable[v]) continue;
    const V3f& p = c.positions[v];
    for (std::size_t t = 0; t < c.triangles.size(); ++t) {
      const auto& tr = c.triangles[t];
      if (!c.deformable[tr[0]]) continue;
      const V3f &a = c.positions[tr[0]], &b = c.positions[tr[1]], &d = c.positions[tr[2]];
      const float den = (b.y - d.y) * (a.x - d.x) + (d.x - b.x) * (a.y - d.y);
      if (std::abs(den) < 1e-14f) continue;
      const float l0 = ((b.y - d.y) * (p.x - d.x) + (d.x - b.x) * (p.y - d.y)) / den;
      const float l1 = ((d.y - a.y) * (p.x - d.x) + (a.x - d.x) * (p.y - d.y)) / den;
      const float l2 = 1 - l0 - l1;
      if (l0 < 0 || l1 < 0 || l2 < 0) continue;
      const float z = l0 * a.z + l1 * b.z + l2 * d.z;
      if (z < p.z - eps) { ++count; break; }
    }
  }
  return count;
}

Character build_default_character(const FaceMeshAsset& asset, const std::string& source, DefaultCharacterReport* report) {
  if (asset.positions.size() != 468) throw std::runtime_error("face mesh: expected 468 vertices");
  DefaultCharacterReport rep;
  Character c;
  c.source = source;
  c.materials = {"skin", "sclera", "iris", "pupil", "teeth", "mouth"};
  for (const auto& p : asset.positions) {
    c.positions.push_back(p * kCmToM);
    c.deformable.push_back(true);
  }
  c.triangles = asset.triangles;
  c.triangle_material.assign(c.triangles.size(), kSkin);
  const int skin_count = static_cast<int>(c.positions.size());
  using namespace landmarks;
  const std::vector<int> upper(kInnerLipUpper.begin(), kInnerLipUpper.end());
  const std::vector<int> lower(kInnerLipLower.begin(), kInnerLipLower.end());
  const std::vector<int> eye_r(kEyeRight.begin(), kEyeRight.end()), eye_l(kEyeLeft.begin(), kEyeLeft.end());
  check_edge_loop(c, upper, false, "inner upper lip");
  check_edge_loop(c, lower, false, "inner lower lip");
  check_edge_loop(c, eye_r, true, "right eye");
  check_edge_loop(c, eye_l, true, "left eye");
  // The upper and lower inner contours share only the corners 78 and 308, so removing the
  // triangles between them separates the lips; no vertex needs duplicating.
  std::vector<int> mouth_loop = upper;
  for (auto it = lower.rbegin() + 1; it + 1 != lower.rend(); ++it) mouth_loop.push_back(*it);
  rep.removed_mouth_triangles = cut_opening(c, mouth_loop);
  rep.removed_eye_triangles = cut_opening(c, eye_r) + cut_opening(c, eye_l);

  Builder b(c);
  const float gap = 0.0005f;
  for (const auto* loop : {&eye_r, &eye_l}) {
    const V3f& c0 = c.positions[(*loop)[0]];
    const V3f& c1 = c.positions[(*loop)[8]];
    V2f centre_xy(0.5f * (c0.x + c1.x), 0);
    for (int v : *loop) centre_xy.y += c.positions[v].y / loop->size();
    float maxd = 0;
    for (int v : *loop) maxd = std::max(maxd, (xy(c.positions[v]) - centre_xy).length());
    const float radius = std::max(0.012f, 1.15f * maxd);
    // Nearby skin must stay in front of the sphere: the lid margin and every skin vertex over it.
    float zc = 1e30f;
    for (int v = 0; v < skin_count; ++v) {
      const float d = (xy(c.positions[v]) - centre_xy).length();
      if (d >= radius) continue;
      const bool on_loop = std::find(loop->begin(), loop->end(), v) != loop->end();
      if (!on_loop && d > 1.6f * maxd) continue;
      zc = std::min(zc, c.positions[v].z - gap - std::sqrt(radius * radius - d * d));
    }
    add_eyeball(c, b, V3f(centre_xy.x, centre_xy.y, zc), radius);
    rep.eyeball_radius = radius;
  }

  // Teeth: rows behind the inner lips, bending back faster than the lips so the ends hide.
  const V3f& up_mid = c.positions[13];
  const V3f& lo_mid = c.positions[14];
  const V3f& corner = c.positions[308];
  const float cx = std::abs(corner.x);
  const float k = 1.3f * (up_mid.z - corner.z) / (cx * cx);
  const float y_mid = 0.5f * (up_mid.y + lo_mid.y);
  const float upper_front = up_mid.z - 0.0035f;
  const float depth = 0.006f, half = 0.95f * cx;
  add_teeth_row(b, half, upper_front, k, depth, y_mid + 0.011f, y_mid + 0.0002f);
  add_teeth_row(b, half, upper_front - 0.0012f, k, depth, y_mid - 0.0002f, y_mid - 0.010f);
  rep.teeth_to_lip = up_mid.z - upper_front;
  // Mouth cavity: an ellipsoid whose front lies just behind both teeth rows.
  const V3f axes(1.5f * cx, 0.02f, 0.05f);
  const int first_cavity_check = skin_count;
  V3f centre(0, y_mid - 0.003f, upper_front - 0.0012f - depth - 0.001f - axes.z);
  auto teeth_inside = [&](const V3f& cc) {
    for (std::size_t v = first_cavity_check; v < c.positions.size(); ++v) {
      const V3f d = c.positions[v] - cc;
      // only teeth vertices: those near the mouth line
      if (std::abs(c.positions[v].y - y_mid) > 0.012f || std::abs(c.positions[v].x) > half + 1e-6f) continue;
      if (c.positions[v].z < cc.z - 0.5f * axes.z) continue;
      const float e = (d.x * d.x) / (axes.x * axes.x) + (d.y * d.y) / (axes.y * axes.y) + (d.z * d.z) / (axes.z * axes.z);
      if (e < 1.0f) return true;
    }
    return false;
  };
  // Teeth vertices are appended after the eyeballs; scan only those.
  for (int guard = 0; guard < 40 && teeth_inside(centre); ++guard) centre.z -= 0.0005f;
  add_ellipsoid(c, b, centre, axes, kMouth);

  for (const auto& [name, lm] : default_keypoint_landmarks()) c.keypoints[name] = lm;
  std::vector<std::string> eyes_brows, mouth;
  for (const auto& [name, lm] : default_keypoint_landmarks())
    (name.rfind("eye", 0) == 0 || name.rfind("brow", 0) == 0 ? eyes_brows : mouth).push_back(name);
  c.regions.push_back({"eyes_brows", eyes_brows, band_auxiliary(c, eyes_brows, skin_count, 0.006f, 0.010f)});
  c.regions.push_back({"mouth", mouth, band_auxiliary(c, mouth, skin_count, 0.005f, 0.010f)});
  rep.region_margin_eyes_brows = region_margin(c, c.regions[0]);
  rep.region_margin_mouth = region_margin(c, c.regions[1]);
  if (rep.region_margin_eyes_brows < 0.003f || rep.region_margin_mouth < 0.003f)
    throw std::runtime_error("default character: a DFFD region's hull leaves too small a margin");
  validate_character(c, source);
  rep.parts_in_front_of_skin = count_parts_in_front_of_skin(c);
  if (report) *report = rep;
  return c;
}

}  // namespace mien::anim
