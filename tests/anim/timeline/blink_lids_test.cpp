// The lids at a blink (issue 7; docs/timeline.md, "The pose", step 9a): at the blink's middle no
// ray cast along the camera's view (-z) through either eye of the posed ICT head meets the
// eyeball first, under a neutral face, a smile (its raised lower lid) and surprise (its raised
// upper lid), with the head still or pitched; the upper lid stops at the lower lid's margin
// rather than overrunning it; a character without the lid sets is left alone.
#include "base/data_path.h"
#include "anim/timeline/timeline.h"

#include <gtest/gtest.h>

#include "tests/anim/built_in_characters.h"
#include "tests/anim/timeline/loaded_timeline_models.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace mien::anim {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

const Character& head() { return test::built_in(true); }
const PerformanceRig& performance() {
  static const PerformanceRig rig = load_default_performance_rig();
  return rig;
}
const FaceAnimator& animator() {
  static const ExpressionRig rig = load_expression_rig(data_path("anim/expression/data/expression_rig.json"));
  static const FaceAnimator a(head(), rig);
  return a;
}

// The posed mesh seen along -z over one eye, 18 mm across and 12 mm up or down of its centre (the
// ICT eyeball's radius is 12 mm): for a point (x, y), the nearest triangle over it in front of the
// eye's centre. Each triangle is marked eyeball, upper lid (all three vertices in `lid_upper`) or
// lower lid (skin with no upper-lid vertex, wholly below the eye's centre in the scan).
class EyeProjection {
 public:
  EyeProjection(const Character& c, const std::vector<Imath::V3f>& p, const char* side) {
    const std::string s(side);
    // The eye's centre in this pose: the pivot carried by the head as the eyeball's mean is.
    const std::vector<int>& eyeball = c.vertex_sets.at("eyeball_" + s);
    Imath::V3f moved(0.0f);
    for (int v : eyeball) moved += (p[v] - c.positions[v]) / static_cast<float>(eyeball.size());
    centre_ = c.pivots.at("eye_" + s) + moved;
    const float in = p[c.keypoint("eye_corner_" + s + "_in")].x, out = p[c.keypoint("eye_corner_" + s + "_out")].x;
    corners_ = {std::min(in, out), std::max(in, out)};
    std::vector<bool> in_lid(p.size(), false);
    for (int v : c.vertex_sets.at("lid_upper_" + s)) in_lid[static_cast<std::size_t>(v)] = true;
    const Imath::V3f pivot = c.pivots.at("eye_" + s);
    columns_.resize(static_cast<std::size_t>(2 * kHalfX / kColumn) + 1);
    for (std::size_t t = 0; t < c.triangles.size(); ++t) {
      const auto& [i, j, k] = c.triangles[t];
      const Imath::V3f a = p[i], b = p[j], cc = p[k];
      const float lo_x = std::min({a.x, b.x, cc.x}), hi_x = std::max({a.x, b.x, cc.x});
      const float lo_y = std::min({a.y, b.y, cc.y}), hi_y = std::max({a.y, b.y, cc.y});
      if (hi_x < centre_.x - kHalfX || lo_x > centre_.x + kHalfX || hi_y < centre_.y - kHalfY || lo_y > centre_.y + kHalfY) continue;
      if (std::max({a.z, b.z, cc.z}) < centre_.z) continue;  // behind the eye's centre: never in front of it
      const std::string& m = c.materials[static_cast<std::size_t>(c.triangle_material[t])];
      const bool upper = in_lid[i] && in_lid[j] && in_lid[k];
      const bool lower = m == "skin" && !in_lid[i] && !in_lid[j] && !in_lid[k] &&
                         std::max({c.positions[i].y, c.positions[j].y, c.positions[k].y}) < pivot.y;
      const Flat f{a, b, cc, m == "sclera" || m == "iris" || m == "pupil" || m == "cornea", upper, lower};
      const int first = std::max(0, static_cast<int>(std::floor((lo_x - (centre_.x - kHalfX)) / kColumn)));
      const int last = std::min(static_cast<int>(columns_.size()) - 1, static_cast<int>(std::floor((hi_x - (centre_.x - kHalfX)) / kColumn)));
      for (int col = first; col <= last; ++col) columns_[static_cast<std::size_t>(col)].push_back(f);
    }
  }
  struct Hit {
    bool any = false, eyeball = false, upper_lid = false;
    bool lower_lid_seen = false;  // a lower-lid triangle lies on the ray in front of the eyeball, seen or not
    float z = 0;
  };
  Hit at(float x, float y) const {
    Hit hit;
    float lower_z = -1e30f, eyeball_z = -1e30f;
    const auto col = static_cast<std::size_t>(std::clamp((x - (centre_.x - kHalfX)) / kColumn, 0.0f, float(columns_.size() - 1)));
    for (const Flat& f : columns_[col]) {
      // Barycentric coordinates of (x, y) in the triangle's projection on the xy plane.
      const float d = (f.b.y - f.c.y) * (f.a.x - f.c.x) + (f.c.x - f.b.x) * (f.a.y - f.c.y);
      if (std::abs(d) < 1e-14f) continue;
      const float u = ((f.b.y - f.c.y) * (x - f.c.x) + (f.c.x - f.b.x) * (y - f.c.y)) / d;
      const float v = ((f.c.y - f.a.y) * (x - f.c.x) + (f.a.x - f.c.x) * (y - f.c.y)) / d;
      if (u < 0 || v < 0 || u + v > 1) continue;
      const float z = u * f.a.z + v * f.b.z + (1 - u - v) * f.c.z;
      if (f.lower_lid) lower_z = std::max(lower_z, z);
      if (f.eyeball) eyeball_z = std::max(eyeball_z, z);
      if (!hit.any || z > hit.z) hit = {true, f.eyeball, f.upper_lid, false, z};
    }
    hit.lower_lid_seen = lower_z > eyeball_z;
    return hit;
  }
  const Imath::V3f& centre() const { return centre_; }
  const std::pair<float, float>& corners() const { return corners_; }  // the corner keypoints' x, increasing
  static constexpr float kHalfX = 0.018f, kHalfY = 0.012f;

 private:
  static constexpr float kColumn = 5e-4f;
  struct Flat {
    Imath::V3f a, b, c;
    bool eyeball, upper_lid, lower_lid;
  };
  Imath::V3f centre_;
  std::pair<float, float> corners_;
  std::vector<std::vector<Flat>> columns_;  // each triangle in the columns it spans
};

// Rays cast along -z through a 0.2 mm grid over the eye: those whose first hit is the eyeball
// (sclera, cornea, iris or pupil) and the tallest run of them in one column; and the upper lid's
// overrun, the most by which (in one column) the upper lid is seen below the top of the lower lid
// (its highest point in front of the eyeball, hidden by the upper lid or not), across the eye but
// for kCanthus at each corner keypoint, where the scanned lids already meet and fold into the
// canthus (and the caruncle lies between them), whatever the seal does.
constexpr float kCanthus = 0.003f;
struct EyeView {
  int eyeball_rays = 0;
  double tallest_slit_mm = 0;
  double overrun_mm = 0;
};
constexpr float kStep = 2e-4f;

EyeView eye_view(const Character& c, const std::vector<Imath::V3f>& p, const char* side) {
  const EyeProjection seen(c, p, side);
  const Imath::V3f& centre = seen.centre();
  EyeView view;
  for (float x = centre.x - EyeProjection::kHalfX; x <= centre.x + EyeProjection::kHalfX; x += kStep) {
    int run = 0, tallest = 0;
    float lowest_upper = 1e30f, lower_top = -1e30f;
    bool lower_ended = false;
    for (float y = centre.y - EyeProjection::kHalfY; y <= centre.y + EyeProjection::kHalfY; y += kStep) {
      const EyeProjection::Hit hit = seen.at(x, y);
      if (hit.eyeball) {
        ++view.eyeball_rays;
        tallest = std::max(tallest, ++run);
      } else {
        run = 0;
      }
      if (hit.upper_lid) lowest_upper = std::min(lowest_upper, y);
      // The lower lid's top: the end of its first run of seen rays from below (not skin apart
      // from it such as the caruncle, with the eyeball seen between).
      if (hit.lower_lid_seen && (lower_top == y - kStep || lower_top < -1e29f) && !lower_ended) lower_top = y;
      else if (lower_top > -1e29f) lower_ended = true;
    }
    view.tallest_slit_mm = std::max(view.tallest_slit_mm, tallest * kStep * 1000.0);
    const bool between_corners = x > seen.corners().first + kCanthus && x < seen.corners().second - kCanthus;
    if (between_corners && lowest_upper < 1e29f && lower_top > -1e29f) view.overrun_mm = std::max(view.overrun_mm, (lower_top - lowest_upper) * 1e3);
  }
  return view;
}

// A frame of `emotion` at `intensity`, the lips at rest, the head and the eyes pitched.
FrameState frame(Emotion emotion, double intensity, double blink, double head_degrees = 0, double gaze_degrees = 0) {
  FrameState f{};
  f.emotion[static_cast<std::size_t>(emotion)] = 1.0;
  f.intensity = intensity;
  f.simple_au = timeline_models().emotion.simple_au(f.emotion, intensity);
  f.lip = {0.0, 0.3, 1.0};
  f.blink = blink;
  f.head_pitch = head_degrees * kDegree;
  f.gaze_pitch = gaze_degrees * kDegree;
  return f;
}

struct Case {
  const char* name;
  Emotion emotion;
  double intensity, head_degrees, gaze_degrees;
};
constexpr Case kCases[] = {{"neutral", Emotion::happiness, 0.0, 0.0, 0.0},
                           {"smile", Emotion::happiness, 0.6, 0.0, 0.0},
                           {"surprise", Emotion::surprise, 0.6, 0.0, 0.0},
                           {"neutral, head up 8", Emotion::happiness, 0.0, 8.0, 0.0},
                           {"smile, head down 8", Emotion::happiness, 0.6, -8.0, 0.0},
                           {"smile, eyes down 15", Emotion::happiness, 0.6, 0.0, -15.0},
                           {"surprise, eyes up 15", Emotion::surprise, 0.6, 0.0, 15.0}};

TEST(BlinkLids, AtABlinksMiddleNoEyeballShowsAndTheUpperLidStopsAtTheLower) {
  for (const Case& k : kCases) {
    const FrameState shut_frame = frame(k.emotion, k.intensity, 1.0, k.head_degrees, k.gaze_degrees);
    const std::vector<Imath::V3f> shut = animator().pose(shut_frame);
    // Without the seal (with the head still, where its offsets are the pose's own frame's).
    std::vector<Imath::V3f> unsealed = shut;
    for (const auto& [v, offset] : animator().lid_seal_offsets(shut_frame)) unsealed[v] -= offset;
    for (std::size_t side = 0; side < kFaceSides.size(); ++side) {
      const char* name = kFaceSides[side].left ? "l" : "r";
      const EyeView seen = eye_view(head(), shut, name);
      std::printf("%s, eye %s shut: %d eyeball rays (slit %.2f mm), upper lid overrun %.2f mm\n", k.name, name,
                  seen.eyeball_rays, seen.tallest_slit_mm, seen.overrun_mm);
      if (k.head_degrees == 0) {
        const EyeView before = eye_view(head(), unsealed, name);
        std::printf("  unsealed: %d eyeball rays (slit %.2f mm), overrun %.2f mm\n", before.eyeball_rays,
                    before.tallest_slit_mm, before.overrun_mm);
        EXPECT_GT(before.eyeball_rays + before.overrun_mm * 100, 50) << k.name << " " << name;  // without the seal the lids are off
      }
      EXPECT_EQ(seen.eyeball_rays, 0) << k.name << " " << name;
      // The seal's 0.3 mm overlap on the limit surface, on the rays' 0.2 mm grid, plus the control
      // margins' stand beyond their limit ones (the seal closes the limit surface the renderer
      // shows): 1.2 mm at most with the head pitched.
      EXPECT_LE(seen.overrun_mm, 1.21) << k.name << " " << name;
    }
  }
}

TEST(BlinkLids, WithTheShotsCameraOffTheAxisTheLidsCloseAlongItsRays) {
  // The demo's camera as the portrait scene places it: half a metre off on the face's midline,
  // 4 degrees below the eyes, so it sees each eye from 3.4 degrees aside.
  const Imath::V3f mid = 0.5f * (head().pivots.at("eye_l") + head().pivots.at("eye_r"));
  const Imath::V3f camera = mid + 0.5f * Imath::V3f(0.0f, -std::sin(4 * kDegree), std::cos(4 * kDegree));
  const LidSeal& seal = *animator().lid_seal();
  const double overlap = performance().lid_seal_overlap_mm * 1e-3;
  for (const Case& k : kCases) {
    if (k.head_degrees != 0) continue;  // the seal's own pose is the head's before it turns
    const FrameState shut = frame(k.emotion, k.intensity, 1.0, 0.0, k.gaze_degrees);
    // The pose the seal starts from: the shut pose without its seal.
    std::vector<Imath::V3f> unsealed = animator().pose(shut);
    for (const auto& [v, offset] : animator().lid_seal_offsets(shut)) unsealed[v] -= offset;
    std::array<Imath::V3f, 2> views, axis;
    for (std::size_t side = 0; side < 2; ++side)
      views[side] = (seal.eye(side)->margins.pivot() - camera).normalized(), axis[side] = Imath::V3f(0, 0, -1);
    std::vector<Imath::V3f> from_camera = unsealed, along_axis = unsealed;
    for (const auto& [v, offset] : seal.offsets(1.0, views, unsealed)) from_camera[v] += offset;
    for (const auto& [v, offset] : seal.offsets(1.0, axis, unsealed)) along_axis[v] += offset;
    // The pose's seal is the camera's one.
    const std::vector<Imath::V3f> posed = animator().pose(shut, camera);
    for (int v : seal.vertices()) EXPECT_LT((posed[v] - from_camera[v]).length(), 1e-7f) << k.name << " " << v;
    for (std::size_t side = 0; side < 2; ++side) {
      const LidSeal::Eye& eye = *seal.eye(side);
      const ViewPlane plane = ViewPlane::looking(views[side]);
      // Seen from the camera, the upper margin's mean rise over the opening's slices above its
      // target (the overlap below the lower margin, both measured on the limit surface): within
      // half the overlap, so on average the upper lid still covers the lower lid's margin.
      const std::vector<LidSlice> sealed = eye.margins.slices(from_camera, plane), off = eye.margins.slices(along_axis, plane);
      double open = 0, open_axis = 0;
      int count = 0;
      for (std::size_t s = eye.first; s <= eye.last; ++s) {
        if (std::isnan(sealed[s].upper) || std::isnan(sealed[s].lower) || std::isnan(off[s].upper) || std::isnan(off[s].lower)) continue;
        open += std::max(0.0, sealed[s].upper - (sealed[s].lower - overlap));
        open_axis += std::max(0.0, off[s].upper - (off[s].lower - overlap));
        ++count;
      }
      ASSERT_GT(count, 0) << k.name;
      std::printf("%s, eye %zu from the camera: upper margin above its target by %.3f mm on average (sealed along the axis: %.3f mm)\n",
                  k.name, side, open / count * 1e3, open_axis / count * 1e3);
      EXPECT_LT(open / count, 0.5 * overlap) << k.name << " " << side;
    }
  }
}

TEST(BlinkLids, TheOpenEyeShowsAndIsLeftAlone) {
  for (const Case& k : kCases) {
    const FrameState open = frame(k.emotion, k.intensity, 0.0, k.head_degrees, k.gaze_degrees);
    EXPECT_TRUE(animator().lid_seal_offsets(open).empty()) << k.name;
    for (const char* name : {"l", "r"}) EXPECT_GT(eye_view(head(), animator().pose(open), name).tallest_slit_mm, 5.0) << k.name;
  }
}

TEST(BlinkLids, TheTurningPassesUpperLidAloneMeasuresAsTheWholeSlicesDo) {
  // LidMargins::slices without the lower lid (the seal's passes) gives the upper margin, its
  // depth and the lid's top bit for bit as the whole measure does, for poses of every case at a
  // blink's middle and half way, seen along and off the head's axis.
  const auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  int measured = 0;
  for (const Case& k : kCases)
    for (double blink : {0.5, 1.0}) {
      const std::vector<Imath::V3f> p = animator().pose(frame(k.emotion, k.intensity, blink, k.head_degrees, k.gaze_degrees));
      for (const Imath::V3f& view : {Imath::V3f(0, 0, -1), Imath::V3f(0.06f, 0.09f, -1).normalized()})
        for (std::size_t side = 0; side < 2; ++side) {
          const auto& eye = animator().lid_seal()->eye(side);
          ASSERT_TRUE(eye.has_value());
          const ViewPlane plane = ViewPlane::looking(view);
          const std::vector<LidSlice> whole = eye->margins.slices(p, plane), upper = eye->margins.slices(p, plane, nullptr, false);
          ASSERT_EQ(whole.size(), upper.size());
          for (std::size_t j = 0; j < whole.size(); ++j) {
            EXPECT_TRUE(same(whole[j].across, upper[j].across) && same(whole[j].upper, upper[j].upper) &&
                        same(whole[j].margin_depth, upper[j].margin_depth) && same(whole[j].top, upper[j].top))
                << k.name << " blink " << blink << " side " << side << " slice " << j;
            EXPECT_TRUE(std::isnan(upper[j].lower));
            measured += !std::isnan(upper[j].upper);
          }
        }
    }
  EXPECT_GT(measured, 0);
}

TEST(BlinkLids, ACharacterWithoutTheLidSetsIsLeftAlone) {
  // The mask has no eye pivots: no seal.
  static const ExpressionRig rig = load_expression_rig(data_path("anim/expression/data/expression_rig.json"));
  const FaceAnimator mask(test::built_in(false), rig);
  EXPECT_FALSE(mask.lid_seal().has_value());
  // A head without one eye's upper-lid set: that eye's lid is not sealed, the other's is.
  Character one_eyed = head();
  one_eyed.vertex_sets.erase("lid_upper_r");
  const std::optional<LidSeal> seal = LidSeal::of(one_eyed, performance());
  ASSERT_TRUE(seal.has_value());
  EXPECT_FALSE(seal->eye(1).has_value());
  EXPECT_TRUE(seal->eye(0).has_value());
  const std::vector<int>& left = head().vertex_sets.at("lid_upper_l");
  const auto moved = seal->offsets(1.0, {Imath::V3f(0, 0, -1), Imath::V3f(0, 0, -1)}, animator().pose(frame(Emotion::happiness, 0.0, 1.0)));
  EXPECT_FALSE(moved.empty());
  for (const auto& [v, offset] : moved) EXPECT_TRUE(std::find(left.begin(), left.end(), v) != left.end()) << v;
  one_eyed.vertex_sets.erase("lid_upper_l");
  EXPECT_FALSE(LidSeal::of(one_eyed, performance()).has_value());
}

}  // namespace
}  // namespace mien::anim
