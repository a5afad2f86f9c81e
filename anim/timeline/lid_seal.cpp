#include "anim/timeline/lid_seal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

namespace mien::anim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Measuring and turning again on the turned lid: the lowest point of a slice may move to another
// edge as the lid turns, and the turn fades above the margin. Three passes left a hairline of one
// or two rays on the eyeball with surprise and the eyes 15 degrees up; five leave none in any case
// of tests/anim/timeline/blink_lids_test.cpp.
constexpr int kPasses = 5;

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Fills each NaN of `values` by the line between its known neighbours (the nearest known value
// beyond the last or before the first); all NaN stays all NaN.
void fill_between(std::vector<double>& values) {
  std::size_t known = values.size();
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::isnan(values[k])) continue;
    if (known == values.size())
      std::fill(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values[k]);
    else
      for (std::size_t j = known + 1; j < k; ++j)
        values[j] = values[known] + (values[k] - values[known]) * double(j - known) / double(k - known);
    known = k;
  }
  if (known != values.size()) std::fill(values.begin() + static_cast<std::ptrdiff_t>(known) + 1, values.end(), values[known]);
}

// The value of `values` (one per slice) at fractional slice `u`, linear between slices.
double at_slice(const std::vector<double>& values, double u) {
  u = std::clamp(u, 0.0, double(values.size() - 1));
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(u));
  const std::size_t k1 = std::min(values.size() - 1, k + 1);
  return values[k] + (u - double(k)) * (values[k1] - values[k]);
}

// The limit position of each of `vertices` as weights over the control vertices, for the
// renderer's subdivision surface (render/subdiv: Catmull-Clark where the character has polygons,
// Loop where it has triangles alone, boundary edges sharp): an interior vertex by one
// Catmull-Clark step and the limit mask of the all-quad ring it then has, (n^2 v + 4 sum e + sum f)
// / (n (n + 5)) (Halstead, Kass and DeRose 1993), or by Loop's limit mask (Hoppe et al. 1994); a
// vertex on one boundary by its cubic B-spline curve's (b0 + 4 v + b1) / 6. A corner or a vertex
// on a non-manifold edge keeps its control position.
std::vector<std::vector<std::pair<int, double>>> limit_stencils(const Character& c, const std::vector<int>& vertices) {
  std::vector<int> wanted(c.positions.size(), -1);
  for (std::size_t j = 0; j < vertices.size(); ++j) wanted[static_cast<std::size_t>(vertices[j])] = static_cast<int>(j);
  // The faces around each wanted vertex: polygon p of n sides is the fan of n - 2 consecutive
  // triangles (Character::polygon_sizes); no sizes, each triangle is a face.
  std::vector<std::vector<int>> faces;
  std::vector<std::vector<std::size_t>> around(vertices.size());
  const auto add_face = [&](std::vector<int> f) {
    bool touched = false;
    for (int v : f)
      if (wanted[static_cast<std::size_t>(v)] >= 0) around[static_cast<std::size_t>(wanted[static_cast<std::size_t>(v)])].push_back(faces.size()), touched = true;
    if (touched) faces.push_back(std::move(f));
  };
  if (c.polygon_sizes.empty()) {
    for (const auto& t : c.triangles) add_face({t[0], t[1], t[2]});
  } else {
    std::size_t first = 0;
    for (int n : c.polygon_sizes) {
      std::vector<int> f(c.triangles[first].begin(), c.triangles[first].end());
      for (std::size_t k = first + 1; k + 2 < first + static_cast<std::size_t>(n); ++k) f.push_back(c.triangles[k][2]);
      add_face(std::move(f));
      first += static_cast<std::size_t>(n) - 2;
    }
  }
  const bool loop = c.polygon_sizes.empty();
  std::vector<std::vector<std::pair<int, double>>> out(vertices.size());
  for (std::size_t j = 0; j < vertices.size(); ++j) {
    const int v = vertices[j];
    std::map<int, double> w;
    // Each neighbour along an edge, with the faces on the edge.
    std::map<int, std::vector<std::size_t>> edges;
    for (std::size_t f : around[j]) {
      const std::vector<int>& face = faces[f];
      const std::size_t n = face.size(), i = static_cast<std::size_t>(std::find(face.begin(), face.end(), v) - face.begin());
      edges[face[(i + 1) % n]].push_back(f);
      edges[face[(i + n - 1) % n]].push_back(f);
    }
    std::vector<int> boundary;
    bool manifold = true;
    for (const auto& [u, on] : edges) {
      if (on.size() == 1) boundary.push_back(u);
      manifold &= on.size() <= 2;
    }
    const auto face_point = [&](std::size_t f, double scale) {
      for (int u : faces[f]) w[u] += scale / double(faces[f].size());
    };
    if (!manifold || (!boundary.empty() && boundary.size() != 2) || edges.size() < 3) {
      w[v] = 1;
    } else if (boundary.size() == 2) {
      w[v] += 4.0 / 6.0, w[boundary[0]] += 1.0 / 6.0, w[boundary[1]] += 1.0 / 6.0;
    } else if (loop) {
      const double n = double(edges.size());
      const double inner = 3.0 / 8.0 + 0.25 * std::cos(2.0 * 3.14159265358979323846 / n);
      const double beta = (5.0 / 8.0 - inner * inner) / n, chi = 1.0 / (3.0 / (8.0 * beta) + n);
      w[v] += 1.0 - n * chi;
      for (const auto& e : edges) w[e.first] += chi;
    } else {
      const double n = double(edges.size()), scale = 1.0 / (n * (n + 5.0));
      // n^2 V', V' = (Q + 2 R + (n - 3) v) / n: Q the mean face point, R the mean edge midpoint.
      w[v] += scale * n * (n - 3.0);
      for (std::size_t f : around[j]) face_point(f, scale);
      for (const auto& e : edges) w[v] += scale, w[e.first] += scale;
      // 4 sum of the edge points (v + u + the two faces' points) / 4, and the sum of the face points.
      for (const auto& [u, on] : edges) {
        w[v] += scale, w[u] += scale;
        for (std::size_t f : on) face_point(f, scale);
      }
      for (std::size_t f : around[j]) face_point(f, scale);
    }
    out[j].assign(w.begin(), w.end());
  }
  return out;
}

using Segment = std::pair<Imath::V3d, Imath::V3d>;

// The eyeball's front segments in one slice, binned by height (as (across, up, toward) from the
// pivot): a lid point's test looks only at the segments whose height range meets the point's bin.
// Testing every segment of the slice for every lid point was most of a 100k-vertex head's pose.
class HeightBins {
 public:
  explicit HeightBins(const std::vector<Segment>& segments) : segments_(segments) {
    if (segments.empty()) return;
    for (const auto& [a, b] : segments) low_ = std::min({low_, a.y, b.y}), high_ = std::max({high_, a.y, b.y});
    // About two segments a bin: a slice's segments are short pieces of one curve.
    const std::size_t count = std::max<std::size_t>(1, segments.size() / 2);
    scale_ = high_ > low_ ? double(count) / (high_ - low_) : 0.0;
    start_.assign(count + 1, 0);
    // A segment goes into every bin its height range meets; bin() rises with height, so a
    // segment that spans a height is in that height's bin.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> meets(segments.size());  // each segment's first and last bin
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const auto& [a, b] = segments[i];
      meets[i] = {static_cast<std::uint32_t>(bin(std::min(a.y, b.y))), static_cast<std::uint32_t>(bin(std::max(a.y, b.y)))};
      for (std::size_t j = meets[i].first; j <= meets[i].second; ++j) ++start_[j + 1];
    }
    for (std::size_t j = 0; j < count; ++j) start_[j + 1] += start_[j];
    entries_.resize(start_.back());
    std::vector<std::size_t> next(start_.begin(), start_.end() - 1);
    front_.assign(count, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const auto& [a, b] = segments[i];
      for (std::size_t j = meets[i].first; j <= meets[i].second; ++j)
        entries_[next[j]++] = static_cast<std::uint32_t>(i), front_[j] = std::max({front_[j], a.z, b.z});
    }
  }
  // Whether a segment that spans height y stands in front of depth z there (further along `toward`).
  bool hides(double y, double z) const {
    if (segments_.empty() || y < low_ || y > high_) return false;
    const std::size_t j = bin(y);
    // In front of every segment of the bin: a segment's depth between its ends is at most their
    // larger one's, give or take rounding far under kRounding.
    if (z > front_[j] + kRounding) return false;
    for (std::size_t e = start_[j]; e < start_[j + 1]; ++e) {
      const auto& [a, b] = segments_[entries_[e]];
      if ((a.y - y) * (b.y - y) > 0) continue;
      const double front = a.y == b.y ? std::max(a.z, b.z) : a.z + (y - a.y) / (b.y - a.y) * (b.z - a.z);
      if (front > z) return true;
    }
    return false;
  }

 private:
  std::size_t bin(double y) const {
    return std::min(start_.size() - 2, static_cast<std::size_t>(std::max(0.0, (y - low_) * scale_)));
  }
  const std::vector<Segment>& segments_;
  double low_ = std::numeric_limits<double>::infinity(), high_ = -std::numeric_limits<double>::infinity(), scale_ = 0;
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> entries_;
  std::vector<double> front_;  // per bin, the largest depth of its segments' ends
  // Metres: the lerp of two depths (millimetres to centimetres) errs by some 1e-18.
  static constexpr double kRounding = 1e-12;
};

}  // namespace

class LidMargins::EyeballFront {
 public:
  double first = kNaN, step = kNaN;  // the slices it was cut for
  std::vector<std::vector<Segment>> segments;  // per slice, the front's pieces
  std::vector<HeightBins> bins;                // per slice, over `segments`
};

ViewPlane ViewPlane::looking(const Imath::V3f& view) {
  const Imath::V3f toward = -view.normalized();
  const Imath::V3f right = (Imath::V3f(1, 0, 0) - Imath::V3f(1, 0, 0).dot(toward) * toward).normalized();
  return {right, toward.cross(right), toward};
}

std::optional<LidMargins> LidMargins::of(const Character& c, std::size_t side, const PerformanceRig& rig) {
  const FaceSide& face_side = kFaceSides[side];
  const std::string s = face_side.left ? "l" : "r";
  const auto pivot = c.pivots.find("eye_" + s);
  const auto upper = c.vertex_sets.find("lid_upper_" + s);
  const auto eyeball = c.vertex_sets.find("eyeball_" + s);
  const auto skin = std::find(c.materials.begin(), c.materials.end(), "skin");
  if (pivot == c.pivots.end() || upper == c.vertex_sets.end() || upper->second.empty() || eyeball == c.vertex_sets.end() ||
      skin == c.materials.end())
    return std::nullopt;
  LidMargins m;
  m.pivot_ = pivot->second;
  m.upper_ = &upper->second;
  m.inner_ = c.keypoint(face_side.eye_corner_in);
  m.outer_ = c.keypoint(face_side.eye_corner_out);
  const float in_x = c.positions[m.inner_].x, out_x = c.positions[m.outer_].x;
  m.count_ = static_cast<std::size_t>(std::floor(std::abs(out_x - in_x) / (rig.lid_seal_slice_mm * 1e-3))) + 1;
  if (m.count_ < 2) return std::nullopt;
  std::vector<bool> in_upper(c.positions.size(), false), in_eyeball(c.positions.size(), false);
  for (int v : upper->second) in_upper[static_cast<std::size_t>(v)] = true;
  for (int v : eyeball->second) in_eyeball[static_cast<std::size_t>(v)] = true;
  const int skin_index = static_cast<int>(skin - c.materials.begin());
  // The lower lid lies within the eyeball's radius below its centre: the skin further down (the
  // cheek, the face below) has folds and gaps of its own.
  float radius = 0;
  for (int v : eyeball->second) radius = std::max(radius, (c.positions[v] - m.pivot_).length());
  const float lo_x = std::min(in_x, out_x), hi_x = std::max(in_x, out_x);
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    const auto& [a, b, cc] = c.triangles[t];
    if (in_eyeball[static_cast<std::size_t>(a)] && in_eyeball[static_cast<std::size_t>(b)] && in_eyeball[static_cast<std::size_t>(cc)]) {
      m.eyeball_triangles_.push_back({a, b, cc});
      continue;
    }
    if (c.triangle_material[t] != skin_index) continue;  // not the lashes standing in front of the lids
    int uppers = 0, below_front = 0, across = 0;
    bool eye = false;
    for (int i : {a, b, cc}) {
      const Imath::V3f d = c.positions[i] - m.pivot_;
      uppers += in_upper[static_cast<std::size_t>(i)];
      eye |= in_eyeball[static_cast<std::size_t>(i)];
      below_front += d.y < 0 && d.y > -radius && d.z > 0;
      across += c.positions[i].x >= lo_x && c.positions[i].x <= hi_x;
    }
    if (eye || across == 0) continue;
    if (uppers == 3) m.upper_triangles_.push_back({a, b, cc});
    // The lower lid: skin wholly below the eye's centre (within its radius) and in front of it in the scan, none of it
    // upper lid. Above it in front lies the eye's opening, so its highest point is the margin.
    else if (uppers == 0 && below_front == 3) m.lower_triangles_.push_back({a, b, cc});
  }
  if (m.upper_triangles_.empty() || m.lower_triangles_.empty()) return std::nullopt;
  m.eyeball_apart_from_upper_ = std::none_of(m.eyeball_triangles_.begin(), m.eyeball_triangles_.end(), [&](const Triangle& t) {
    return in_upper[static_cast<std::size_t>(t.a)] || in_upper[static_cast<std::size_t>(t.b)] || in_upper[static_cast<std::size_t>(t.c)];
  });
  // Each set of triangles indexes its own list of vertices (the lids' list begins with the upper
  // lid's), so that each vertex is projected once a call.
  const auto index_locally = [&](std::vector<Triangle>& triangles, std::vector<int>& vertices, std::vector<int>& local) {
    for (Triangle& t : triangles)
      for (int* v : {&t.a, &t.b, &t.c}) {
        int& j = local[static_cast<std::size_t>(*v)];
        if (j < 0) j = static_cast<int>(vertices.size()), vertices.push_back(*v);
        *v = j;
      }
  };
  std::vector<int> local(c.positions.size(), -1);
  index_locally(m.upper_triangles_, m.lid_vertices_, local);
  m.upper_vertex_count_ = m.lid_vertices_.size();
  index_locally(m.lower_triangles_, m.lid_vertices_, local);
  std::vector<int> eyeball_local(c.positions.size(), -1);
  index_locally(m.eyeball_triangles_, m.eyeball_vertices_, eyeball_local);
  m.stencil_first_.push_back(0);
  for (const auto& stencil : limit_stencils(c, m.lid_vertices_)) {
    for (const auto& [v, w] : stencil) m.stencil_vertices_.push_back(v), m.stencil_weights_.push_back(static_cast<float>(w));
    m.stencil_first_.push_back(static_cast<int>(m.stencil_vertices_.size()));
  }
  return m;
}

std::vector<Imath::V3f> LidMargins::on_limit(const std::vector<Imath::V3f>& positions) const {
  std::vector<Imath::V3f> out = positions;
  for (std::size_t j = 0; j < lid_vertices_.size(); ++j) {
    Imath::V3f limit(0.0f);
    for (int e = stencil_first_[j]; e < stencil_first_[j + 1]; ++e)
      limit += stencil_weights_[static_cast<std::size_t>(e)] * positions[static_cast<std::size_t>(stencil_vertices_[static_cast<std::size_t>(e)])];
    out[static_cast<std::size_t>(lid_vertices_[j])] = limit;
  }
  return out;
}

std::vector<LidSlice> LidMargins::slices(const std::vector<Imath::V3f>& p, const ViewPlane& view, EyeballFront* kept,
                                         bool lower_lid) const {
  const auto project = [&](const Imath::V3f& q) {
    const Imath::V3f d = q - pivot_;
    return Imath::V3d(d.dot(view.right), d.dot(view.up), d.dot(view.toward));
  };
  // The lids' vertices on the limit surface, as the view sees them (the upper lid's first).
  const std::size_t lid_count = lower_lid ? lid_vertices_.size() : upper_vertex_count_;
  std::vector<Imath::V3d> lid(lid_count);
  for (std::size_t j = 0; j < lid_count; ++j) {
    Imath::V3f limit(0.0f);
    for (int e = stencil_first_[j]; e < stencil_first_[j + 1]; ++e)
      limit += stencil_weights_[static_cast<std::size_t>(e)] * p[static_cast<std::size_t>(stencil_vertices_[static_cast<std::size_t>(e)])];
    lid[j] = project(limit);
  }
  const double first = project(p[inner_]).x, step = (project(p[outer_]).x - first) / double(count_ - 1);
  std::vector<LidSlice> out(count_, LidSlice{0, kNaN, kNaN, kNaN, kNaN});
  for (std::size_t k = 0; k < count_; ++k) out[k].across = first + double(k) * step;
  // Where each triangle's edges cross each slice's plane: the segment (two points, or none) of
  // the triangle in the slice, as (across, up, toward) from the pivot; `at` the projected vertices
  // the triangles index.
  const auto cut = [&](const std::vector<Imath::V3d>& at, const std::vector<Triangle>& triangles, const auto& take) {
    for (const Triangle& t : triangles) {
      const Imath::V3d v[3] = {at[t.a], at[t.b], at[t.c]};
      const double k_lo = (std::min({v[0].x, v[1].x, v[2].x}) - first) / step;
      const double k_hi = (std::max({v[0].x, v[1].x, v[2].x}) - first) / step;
      const long from = std::max(0L, static_cast<long>(std::ceil(std::min(k_lo, k_hi))));
      const long to = std::min(static_cast<long>(count_) - 1, static_cast<long>(std::floor(std::max(k_lo, k_hi))));
      for (long k = from; k <= to; ++k) {
        const std::size_t slice = static_cast<std::size_t>(k);
        const double x = out[slice].across;
        Imath::V3d ends[2];
        int found = 0;
        for (int e = 0; e < 3 && found < 2; ++e) {
          const Imath::V3d& a = v[e];
          const Imath::V3d& b = v[(e + 1) % 3];
          if ((a.x - x) * (b.x - x) > 0 || a.x == b.x) continue;
          ends[found++] = a + ((x - a.x) / (b.x - a.x)) * (b - a);
        }
        if (found == 2) take(slice, ends[0], ends[1]);
      }
    }
  };
  // The eyeball's front in each slice: its segments, so that a lid point is seen only in front of it.
  EyeballFront fresh;
  EyeballFront& front = kept && eyeball_apart_from_upper_ ? *kept : fresh;
  if (front.bins.empty() || front.first != first || front.step != step) {
    front.first = first, front.step = step;
    front.bins.clear();
    front.segments.assign(count_, {});
    std::vector<Imath::V3d> eyeball(eyeball_vertices_.size());
    for (std::size_t j = 0; j < eyeball.size(); ++j) eyeball[j] = project(p[static_cast<std::size_t>(eyeball_vertices_[j])]);
    cut(eyeball, eyeball_triangles_, [&](std::size_t k, const Imath::V3d& a, const Imath::V3d& b) {
      if (a.z > 0 || b.z > 0) front.segments[k].emplace_back(a, b);
    });
    front.bins.reserve(count_);
    for (const std::vector<Segment>& segments : front.segments) front.bins.emplace_back(segments);
  }
  const auto seen = [&](std::size_t k, const Imath::V3d& q) {
    return q.z > 0 && !front.bins[k].hides(q.y, q.z);  // in front of the pivot and of the eyeball
  };
  cut(lid, upper_triangles_, [&](std::size_t k, const Imath::V3d& a, const Imath::V3d& b) {
    LidSlice& s = out[k];
    for (const Imath::V3d& q : {a, b}) {
      if (!seen(k, q)) continue;
      if (std::isnan(s.upper) || q.y < s.upper) s.upper = q.y, s.margin_depth = q.z;
      if (std::isnan(s.top) || q.y > s.top) s.top = q.y;
    }
  });
  if (!lower_lid) return out;
  // The lower lid's seen segments as height intervals: its margin is the top of the run of them
  // that rises from the lid's bottom, so that skin apart from it (the caruncle in the inner corner,
  // with the eyeball seen below it) is no margin.
  std::vector<std::vector<std::pair<double, double>>> lower(count_);
  cut(lid, lower_triangles_, [&](std::size_t k, const Imath::V3d& a, const Imath::V3d& b) {
    const bool sa = seen(k, a), sb = seen(k, b);
    if (sa && sb) lower[k].emplace_back(std::min(a.y, b.y), std::max(a.y, b.y));
    else if (sa || sb) lower[k].emplace_back(sa ? a.y : b.y, sa ? a.y : b.y);
  });
  // Joins within this: the segments of one strip of triangles share their ends, up to rounding.
  constexpr double kJoin = 1e-6;
  for (std::size_t k = 0; k < count_; ++k) {
    std::vector<std::pair<double, double>>& spans = lower[k];
    if (spans.empty()) continue;
    std::sort(spans.begin(), spans.end());
    double top = spans.front().second;
    for (const auto& [low, high] : spans) {
      if (low > top + kJoin) break;
      top = std::max(top, high);
    }
    out[k].lower = top;
  }
  return out;
}

std::optional<LidSeal> LidSeal::of(const Character& c, const PerformanceRig& rig) {
  LidSeal seal;
  seal.overlap_ = rig.lid_seal_overlap_mm * 1e-3;
  const ViewPlane front = ViewPlane::looking(Imath::V3f(0, 0, -1));
  bool any = false;
  for (std::size_t side = 0; side < kFaceSides.size(); ++side) {
    std::optional<LidMargins> margins = LidMargins::of(c, side, rig);
    if (!margins) continue;
    // The eye's opening: the slices where the scan's margins stand at least lid_seal_opening_mm
    // apart as the camera sees them. Beyond it, towards the corner keypoints, the scanned lids
    // already meet (the inner corner's caruncle lies between them there).
    const std::vector<LidSlice> scan = margins->slices(c.positions, front);
    std::size_t first = scan.size(), last = 0;
    for (std::size_t k = 0; k < scan.size(); ++k)
      if (scan[k].upper - scan[k].lower >= rig.lid_seal_opening_mm * 1e-3) first = std::min(first, k), last = std::max(last, k);
    if (first > last) continue;
    seal.vertices_.insert(seal.vertices_.end(), margins->upper_vertices().begin(), margins->upper_vertices().end());
    seal.eyes_[side] = Eye{std::move(*margins), first, last, false};
    any = true;
  }
  if (!any) return std::nullopt;
  std::sort(seal.vertices_.begin(), seal.vertices_.end());
  seal.vertices_.erase(std::unique(seal.vertices_.begin(), seal.vertices_.end()), seal.vertices_.end());
  for (std::optional<Eye>& eye : seal.eyes_)
    if (eye)
      eye->eyeball_apart_from_seal = std::none_of(eye->margins.eyeball_vertices().begin(), eye->margins.eyeball_vertices().end(),
                                                  [&](int v) { return std::binary_search(seal.vertices_.begin(), seal.vertices_.end(), v); });
  return seal;
}

void LidSeal::turn_lid(const Eye& eye, const ViewPlane& view, const std::vector<double>& target,
                       LidMargins::EyeballFront& front, std::vector<Imath::V3f>& positions) const {
  const Imath::V3f& pivot = eye.margins.pivot();
  for (int pass = 0; pass < kPasses; ++pass) {
    const std::vector<LidSlice> s = eye.margins.slices(positions, view, &front, false);
    // Each slice's turn: the margin's point goes round the pivot's `right` axis to the target
    // height. None outside the opening, so the turn falls to nothing over one slice past its ends.
    std::vector<double> turn(s.size(), 0.0), margin(s.size(), kNaN);
    double top = 0;
    int tops = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      margin[k] = s[k].upper;
      if (!std::isnan(s[k].top)) top += s[k].top, ++tops;
      if (k < eye.first || k > eye.last) continue;
      if (std::isnan(s[k].upper) || std::isnan(target[k])) {
        turn[k] = kNaN;
        continue;
      }
      const double radius = std::hypot(s[k].upper, s[k].margin_depth);
      turn[k] = std::atan2(s[k].upper, s[k].margin_depth) - std::asin(std::clamp(target[k] / radius, -1.0, 1.0));
    }
    fill_between(turn);
    fill_between(margin);
    if (tops == 0 || std::isnan(margin.front())) return;
    // The fade ends at the lid's top, one height for the eye (the mean of the slices' tops: the
    // lid's top edge is ragged where the scanned blink's 1 mm contour cut it).
    top /= tops;
    const double first = s.front().across, step = (s.back().across - first) / double(s.size() - 1);
    for (int v : eye.margins.upper_vertices()) {
      Imath::V3f& q = positions[v];
      const Imath::V3f d = q - pivot;
      const double across = d.dot(view.right), h = d.dot(view.up), w = d.dot(view.toward);
      const double u = (across - first) / step;
      const double phi = at_slice(turn, u);
      if (phi == 0) continue;
      // Fading (smoothstep) from the margin to the lid's top, so the lid above stays where the skin joins it.
      const double low = at_slice(margin, u);
      const double weight = top > low ? 1.0 - smoothstep((h - low) / (top - low)) : 1.0;
      const double c = std::cos(phi * weight), sn = std::sin(phi * weight);
      // Down positive: the angle up from `toward` decreases by phi * weight.
      const double h1 = h * c - w * sn, w1 = w * c + h * sn;
      q = pivot + static_cast<float>(across) * view.right + static_cast<float>(h1) * view.up + static_cast<float>(w1) * view.toward;
    }
  }
}

std::vector<std::pair<int, Imath::V3f>> LidSeal::offsets(double blink, const std::array<Imath::V3f, 2>& views,
                                                         const std::vector<Imath::V3f>& positions) const {
  std::vector<std::pair<int, Imath::V3f>> out;
  const double b = std::clamp(blink, 0.0, 1.0);
  // The seal's share of the way to the lower margin: b squared, so it closes the shut lid and
  // leaves a half-closed one nearly as DFFD puts it (b alone would hurry the blink's closing half).
  const double share = b * b;
  if (share == 0) return out;
  std::vector<Imath::V3f> moved = positions;
  for (std::size_t side = 0; side < eyes_.size(); ++side) {
    const std::optional<Eye>& eye = eyes_[side];
    if (!eye) continue;
    const ViewPlane plane = ViewPlane::looking(views[side]);
    // The passes move the upper lids alone: where no eyeball vertex is in one, the eye's measure
    // and its passes share one cut of its eyeball's front.
    LidMargins::EyeballFront front;
    const std::vector<LidSlice> s = eye->margins.slices(positions, plane, eye->eyeball_apart_from_seal ? &front : nullptr);
    std::vector<double> target(s.size(), kNaN);
    for (std::size_t k = eye->first; k <= eye->last; ++k)
      if (!std::isnan(s[k].upper) && !std::isnan(s[k].lower))
        target[k] = s[k].upper + share * (s[k].lower - overlap_ - s[k].upper);
    turn_lid(*eye, plane, target, front, moved);
  }
  for (int v : vertices_)
    if (moved[v] != positions[v]) out.emplace_back(v, moved[v] - positions[v]);
  return out;
}

}  // namespace mien::anim
