#include "anim/dffd/face_deformer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <tuple>
#include <stdexcept>

namespace mien::anim {
namespace {

// The slit between the lips in the frontal plane: piecewise linear in x through the mouth
// corners and the midpoints of the inner upper and lower lip keypoints.
struct MouthSlit {
  std::vector<Imath::V2d> points;  // sorted by x

  MouthSlit(const Character& c, const FacePlane& plane) {
    const auto xy = [&](Keypoint k) { return plane.at(c, c.keypoint(k)); };
    points = {xy(Keypoint::mouth_corner_r), (xy(Keypoint::lip_upper_low_r) + xy(Keypoint::lip_lower_top_r)) * 0.5,
              (xy(Keypoint::lip_upper_low) + xy(Keypoint::lip_lower_top)) * 0.5,
              (xy(Keypoint::lip_upper_low_l) + xy(Keypoint::lip_lower_top_l)) * 0.5, xy(Keypoint::mouth_corner_l)};
    std::sort(points.begin(), points.end(), [](auto& a, auto& b) { return a.x < b.x; });
  }

  double y_at(double x) const {
    if (x <= points.front().x) return points.front().y;
    for (std::size_t i = 1; i < points.size(); ++i)
      if (x <= points[i].x) {
        const double t = (x - points[i - 1].x) / (points[i].x - points[i - 1].x);
        return points[i - 1].y + t * (points[i].y - points[i - 1].y);
      }
    return points.back().y;
  }
};

}  // namespace

struct FaceDeformer::RegionField {
  std::vector<std::size_t> moving;  // control i < moving.size() is keypoint moving[i] (KeypointIndex)
  std::vector<int> vertices;        // the skin vertices the region's coordinates are of
  SibsonCoordinates coordinates;
  std::vector<float> share;         // per vertex: its weight among the regions it lies in
};

FaceDeformer::FaceDeformer(const Character& character)
    : character_(character), index_(character.keypoints), plane_(character) {
  // Neutral lips touch: the upper and lower inner-lip vertices lie (almost) on each other, so in
  // the plain frontal embedding they would share Sibson neighbours and could not part. The mouth
  // region is therefore embedded "opened": every vertex on the lower side of the slit (judged by
  // its skin triangles, so the two copies of a cut contour vertex fall on their own sides) moves
  // down by `shift` * taper(x), the taper falling to 0 at the corners where the lips join,
  // which keeps the embedding continuous wherever the skin is.
  const MouthSlit slit(character, plane_);
  const Imath::V2d corner_l = plane_.at(character, character.keypoint(Keypoint::mouth_corner_l));
  const Imath::V2d corner_r = plane_.at(character, character.keypoint(Keypoint::mouth_corner_r));
  const double mouth_centre_x = 0.5 * (corner_l.x + corner_r.x);
  const double mouth_half_width = 0.5 * std::abs(corner_l.x - corner_r.x);
  const Imath::V2d upper_top = plane_.at(character, character.keypoint(Keypoint::lip_upper_top));
  const Imath::V3f chin = character.positions[character.keypoint(Keypoint::chin)];
  // Half the lip-to-chin height: wider than any neutral gap, small against the region.
  const double shift = 0.5 * std::abs(character.positions[character.keypoint(Keypoint::lip_upper_top)].y - chin.y);

  const std::size_t n = character.positions.size();
  std::vector<Imath::V2d> centroid_sum(n, Imath::V2d(0.0));
  std::vector<int> incident(n, 0);
  for (std::size_t t = 0; t < character.triangles.size(); ++t) {
    const auto& tri = character.triangles[t];
    const Imath::V3f c = (character.positions[tri[0]] + character.positions[tri[1]] + character.positions[tri[2]]) / 3.0f;
    for (int v : tri) {
      centroid_sum[v] += plane_(c);
      ++incident[v];
    }
  }

  // A full head's lips fold back into the mouth: each lip's lining lies behind its red, over the
  // same point of the plane, yet lip suck, press and funnel move the two apart. The opened
  // embedding unfolds the linings into the opening: a lining vertex (skin facing away from the
  // plane, over the mouth, within 1.5 lip heights of the slit, deeper than the inner lip
  // contour) moves from the slit into the opening by its depth behind the contour (the lining
  // runs about straight back, so depth is distance along it), tapered like the opening and
  // capped at 0.45 of it so that the upper and lower linings never meet. The rig's lining
  // keypoints (docs/character.md) then move them. Its side of the slit is judged by its triangles
  // like any vertex's, so a deep lower lining that curls up behind the upper lip unfolds from the
  // upper side; a measured alternative, the side of the lip it is joined to, did worse (AU16 44 %).
  // A face mask has no lining, and nothing of it moves.
  const std::vector<Imath::V3f> normals = vertex_normals(character);
  const double contour_depth = 0.5 * (plane_.depth(character.positions[character.keypoint(Keypoint::lip_upper_low)]) +
                                      plane_.depth(character.positions[character.keypoint(Keypoint::lip_lower_top)]));
  const double lip_height = std::abs(upper_top.y - slit.y_at(upper_top.x));
  std::vector<bool> below(n, false), lining(n, false);
  for (std::size_t v = 0; v < n; ++v) {
    if (!incident[v]) continue;
    below[v] = centroid_sum[v].y / incident[v] < slit.y_at(centroid_sum[v].x / incident[v]);
    const Imath::V3f& p = character.positions[v];
    const Imath::V2d e = plane_(p);
    lining[v] = character.deformable[v] && normals[v].dot(plane_.outward(p)) < 0 &&
                std::abs(e.x - mouth_centre_x) < mouth_half_width && std::abs(e.y - slit.y_at(e.x)) < 1.5 * lip_height &&
                plane_.depth(p) < contour_depth;
  }
  opened_.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    Imath::V2d e = plane_.at(character, static_cast<int>(v));
    const double u = (e.x - mouth_centre_x) / mouth_half_width;
    const double taper = std::max(0.0, 1.0 - u * u);
    if (lining[v]) {
      const double into = std::min(contour_depth - plane_.depth(character.positions[v]), 0.45 * shift) * taper;
      e.y = below[v] ? slit.y_at(e.x) - shift * taper + into : slit.y_at(e.x) - into;
    } else if (below[v]) {
      e.y -= shift * taper;
    }
    opened_[v] = e;
  }

  std::vector<RegionField> fields;
  for (const Character::Region& r : character.regions) fields.push_back(build_region(r));

  // Overlapping regions share a vertex by its depth inside each hull (0 at the hull, so the blend
  // is continuous); a vertex inside one region only keeps its full displacement.
  std::vector<float> depth_sum(n, 0.0f);
  for (const RegionField& field : fields)
    for (std::size_t k = 0; k < field.vertices.size(); ++k) depth_sum[field.vertices[k]] += field.share[k];
  for (RegionField& field : fields)
    for (std::size_t k = 0; k < field.vertices.size(); ++k)
      if (field.share[k] > 0) field.share[k] /= depth_sum[field.vertices[k]];
  compose(fields);
}

Imath::V2d FaceDeformer::embed(const std::string& region, int vertex) const {
  for (const Region& r : regions_)
    if (r.name == region) return embed_vertex(r.opens_mouth, vertex);
  throw std::out_of_range("no DFFD region '" + region + "'");
}

Imath::V2d FaceDeformer::embed_vertex(bool opens_mouth, int vertex) const {
  return opens_mouth ? opened_[vertex] : plane_.at(character_, vertex);
}

FaceDeformer::RegionField FaceDeformer::build_region(const Character::Region& r) {
  // The region that moves the inner lips is embedded with the mouth opened.
  const bool opens_mouth = std::find(r.keypoints.begin(), r.keypoints.end(), name(Keypoint::lip_upper_low)) != r.keypoints.end();
  std::vector<Imath::V2d> controls;
  std::vector<std::size_t> moving;
  for (const std::string& name : r.keypoints) {
    controls.push_back(embed_vertex(opens_mouth, character_.keypoint(name)));
    moving.push_back(index_.of(name));
  }
  for (int v : r.auxiliary) controls.push_back(embed_vertex(opens_mouth, v));
  std::vector<int> vertices;
  std::vector<Imath::V2d> points;
  for (std::size_t v = 0; v < character_.positions.size(); ++v) {
    if (!character_.deformable[v]) continue;
    vertices.push_back(static_cast<int>(v));
    points.push_back(embed_vertex(opens_mouth, static_cast<int>(v)));
  }
  try {
    SibsonCoordinates coordinates(controls, points);
    // Each vertex's depth inside the controls' hull; the constructor turns depths into shares.
    std::vector<Imath::V2f> control_xy;
    for (const Imath::V2d& p : controls) control_xy.emplace_back(p);
    const std::vector<Imath::V2f> hull = convex_hull_xy(control_xy);
    std::vector<float> depth(vertices.size(), 0.0f);
    for (std::size_t k = 0; k < vertices.size(); ++k)
      if (!coordinates.neighbours(k).empty()) depth[k] = std::max(hull_inside_distance(hull, Imath::V2f(points[k])), 1e-9f);
    regions_.push_back(Region{r.name, opens_mouth});
    return RegionField{std::move(moving), std::move(vertices), std::move(coordinates), std::move(depth)};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("region '" + r.name + "': " + e.what());
  }
}

void FaceDeformer::compose(const std::vector<RegionField>& fields) {
  if (index_.size() > std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("DFFD: more than 65535 keypoints");
  struct Entry {
    int vertex;
    std::uint16_t keypoint;
    std::uint16_t region;  // so that a vertex's regions add up in one order
    double weight;
  };
  std::vector<Entry> entries;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const RegionField& field = fields[f];
    for (std::size_t k = 0; k < field.vertices.size(); ++k) {
      const std::span<const int> controls = field.coordinates.neighbours(k);
      const std::span<const double> weights = field.coordinates.weights(k);
      for (std::size_t j = 0; j < controls.size(); ++j)
        if (static_cast<std::size_t>(controls[j]) < field.moving.size())
          entries.push_back({field.vertices[k], static_cast<std::uint16_t>(field.moving[controls[j]]),
                             static_cast<std::uint16_t>(f), field.share[k] * weights[j]});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.vertex, a.keypoint, a.region) < std::tie(b.vertex, b.keypoint, b.region);
  });
  // A vertex's row: its keypoints in order, each weight summed over its regions.
  struct Row {
    int vertex;
    std::vector<std::pair<std::uint16_t, float>> entries;
  };
  std::vector<Row> rows;
  for (std::size_t e = 0; e < entries.size();) {
    Row& row = rows.emplace_back(Row{entries[e].vertex, {}});
    for (; e < entries.size() && entries[e].vertex == row.vertex;) {
      const std::uint16_t keypoint = entries[e].keypoint;
      double weight = 0;
      for (; e < entries.size() && entries[e].vertex == row.vertex && entries[e].keypoint == keypoint; ++e)
        weight += entries[e].weight;
      row.entries.emplace_back(keypoint, static_cast<float>(weight));
    }
  }
  // Rows of one length run together, so the per-frame loop over a row's entries ends where the
  // branch predictor expects (rows of 3 to 20-odd entries in vertex order cost a misprediction a
  // row, about half of the product's time on the 100k-vertex head).
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.entries.size() < b.entries.size(); });
  row_begin_.push_back(0);
  for (const Row& row : rows) {
    row_vertex_.push_back(row.vertex);
    for (const auto& [keypoint, weight] : row.entries) {
      keypoint_.push_back(keypoint);
      weight_.push_back(weight);
    }
    row_begin_.push_back(static_cast<std::uint32_t>(keypoint_.size()));
  }
}

void FaceDeformer::deform(const KeypointOffsets& offsets, std::vector<Imath::V3f>& positions) const {
  if (offsets.size() != index_.size()) throw std::invalid_argument("FaceDeformer: offsets of another character");
  positions.assign(character_.positions.begin(), character_.positions.end());
  // Eqs. 1 and 2: one sparse product of the composed weights and the keypoint offsets.
  for (std::size_t r = 0; r < row_vertex_.size(); ++r) {
    float x = 0, y = 0, z = 0;
    for (std::uint32_t k = row_begin_[r]; k < row_begin_[r + 1]; ++k) {
      const Imath::V3f& d = offsets[keypoint_[k]];
      const float w = weight_[k];
      x += w * d.x;
      y += w * d.y;
      z += w * d.z;
    }
    positions[row_vertex_[r]] += Imath::V3f(x, y, z);
  }
}

}  // namespace mien::anim
