#include "anim/timeline/performance.h"

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/read_json.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mien::anim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The keypoints the jaw carries: the chin and the lower lip (paper keypoints).
constexpr Keypoint kCarried[] = {Keypoint::chin,           Keypoint::lip_lower_top,      Keypoint::lip_lower_bottom,
                                 Keypoint::lip_lower_top_l, Keypoint::lip_lower_top_r,    Keypoint::lip_lower_bottom_l,
                                 Keypoint::lip_lower_bottom_r};

}  // namespace

PerformanceRig load_performance_rig(const std::filesystem::path& file) {
  const nlohmann::json j = read_json(file);
  const auto value = [&](const char* key, double low, double high) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_object() || !j[key].contains("value") ||
        !j[key]["value"].is_number())
      throw InputError(file.string(), 0, std::string("missing number '") + key + ".value'");
    const double v = j[key]["value"].get<double>();
    if (!(v >= low && v <= high))
      throw InputError(file.string(), 0,
                       std::string(key) + ".value must lie in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    return v;
  };
  PerformanceRig r{value("rest_closure_lower_share", 0, 1), value("jaw_share", 0, 1), value("jaw_max_degrees", 0, 45),
                   value("jaw_forward_from_degrees", 0, 45), value("jaw_forward_mm_per_degree", 0, 2),
                   value("blink_gap_min_s", 0, 60), value("blink_gap_mean_s", 0.01, 600), value("blink_clause_end_chance", 0, 1),
                   value("blink_duration_min_s", 0.01, 2), value("blink_duration_max_s", 0.01, 2),
                   value("blink_close_share", 0.05, 0.95), value("blink_shut_s", 0, 1), value("blink_stress_envelope", 0, 1),
                   value("gaze_fixation_min_s", 0.05, 60), value("gaze_fixation_max_s", 0.05, 60),
                   value("gaze_saccade_mean_degrees", 0, 30), value("gaze_saccade_max_degrees", 0, 45),
                   value("gaze_saccade_ms_per_degree", 0, 20), value("gaze_saccade_base_ms", 0, 200),
                   value("gaze_away_degrees", 0, 45), value("lid_follow_pitch", 0, 1), {},
                   value("head_nod_degrees", 0, 20), value("head_nod_s", 0.05, 5), value("head_nod_gap_min_s", 0, 10),
                   value("head_drift_degrees", 0, 20), 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // the rest set below
  const auto& emotions = j.contains("head_emotion_degrees") ? j["head_emotion_degrees"].value("value", nlohmann::json())
                                                            : nlohmann::json();
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    const std::string key(kEmotionNames[e]);
    if (!emotions.is_object() || !emotions.contains(key) || !emotions[key].is_number())
      throw InputError(file.string(), 0, "missing number 'head_emotion_degrees.value." + key + "'");
    r.head_emotion_degrees[e] = emotions[key].get<double>();
  }
  const auto& neck = j.contains("head_neck_blend_m") ? j["head_neck_blend_m"].value("value", nlohmann::json()) : nlohmann::json();
  if (!neck.is_array() || neck.size() != 2 || !neck[0].is_number() || !neck[1].is_number() ||
      !(neck[0].get<double>() >= 0 && neck[1].get<double>() > neck[0].get<double>()))
    throw InputError(file.string(), 0, "head_neck_blend_m.value must be [top, bottom] metres, 0 <= top < bottom");
  r.neck_blend_top_m = neck[0].get<double>();
  r.neck_blend_bottom_m = neck[1].get<double>();
  r.labiodental_lip_ahead_m = value("labiodental_lip_ahead_m", 0, 0.01);
  r.tongue_tip_reach_m = value("tongue_tip_reach_m", 0.001, 0.2);
  r.tongue_floor_depth_m = value("tongue_floor_depth_m", 0.001, 0.05);
  r.tongue_ridge_clearance_m = value("tongue_ridge_clearance_m", 0, 0.01);
  r.tongue_low_m = value("tongue_low_m", 0, 0.02);
  r.tongue_low_reach_m = value("tongue_low_reach_m", 0.001, 0.2);
  r.gaze_named_degrees = value("gaze_named_degrees", 0, 45);
  r.gaze_target_max_degrees = value("gaze_target_max_degrees", 0, 60);
  r.gaze_eye_only_degrees = value("gaze_eye_only_degrees", 0, 90);
  r.gaze_head_slope = value("gaze_head_slope", 0, 1);
  r.gaze_head_lag_s = value("gaze_head_lag_s", 0, 1);
  r.gaze_head_base_ms = value("gaze_head_base_ms", 1, 2000);
  r.gaze_head_ms_per_degree = value("gaze_head_ms_per_degree", 0, 100);
  r.lid_seal_slice_mm = value("lid_seal_slice_mm", 0.05, 5);
  r.lid_seal_overlap_mm = value("lid_seal_overlap_mm", 0, 1);
  r.lid_seal_opening_mm = value("lid_seal_opening_mm", 0, 10);
  r.gaze_camera_distance_m = value("gaze_camera_distance_m", 0.1, 100);
  r.gaze_named_distance_m = value("gaze_named_distance_m", 0.1, 100);
  r.gaze_away_distance_m = value("gaze_away_distance_m", 0.1, 100);
  if (r.blink_duration_max_s < r.blink_duration_min_s || r.gaze_fixation_max_s < r.gaze_fixation_min_s)
    throw InputError(file.string(), 0, "a _max value is below its _min");
  return r;
}

PerformanceRig load_default_performance_rig() {
  return load_performance_rig(data_path("anim/timeline/data/performance.json"));
}

KeypointOffsets rest_closure(const NeutralFace& face, const std::vector<KeypointFollow>& follows,
                             const PerformanceRig& rig) {
  struct Pair {
    Keypoint upper_low, upper_top, lower_top, lower_bottom;
  };
  constexpr Pair pairs[] = {
      {Keypoint::lip_upper_low, Keypoint::lip_upper_top, Keypoint::lip_lower_top, Keypoint::lip_lower_bottom},
      {Keypoint::lip_upper_low_l, Keypoint::lip_upper_top_l, Keypoint::lip_lower_top_l, Keypoint::lip_lower_bottom_l},
      {Keypoint::lip_upper_low_r, Keypoint::lip_upper_top_r, Keypoint::lip_lower_top_r, Keypoint::lip_lower_bottom_r}};
  KeypointOffsets o = face.still();
  const float lower = static_cast<float>(rig.rest_closure_lower_share);
  for (const Pair& p : pairs) {
    const Imath::V3f gap = face.at(p.upper_low) - face.at(p.lower_top);
    for (Keypoint k : {p.lower_top, p.lower_bottom}) o.add(k, lower * gap);
    for (Keypoint k : {p.upper_low, p.upper_top}) o.add(k, -(1.0f - lower) * gap);
  }
  apply_follows(follows, o);
  return o;
}

std::optional<Jaw> Jaw::of(const Character& c, const PerformanceRig& rig) {
  if (!c.pivots.contains("jaw")) return std::nullopt;
  return Jaw(c, rig);
}

Jaw::Jaw(const Character& c, const PerformanceRig& rig) : character_(&c), rig_(rig), pivot_(c.pivots.at("jaw")) {
  if (const auto set = c.vertex_sets.find("jaw"); set != c.vertex_sets.end()) vertices_ = &set->second;
  lower_lip_arm_ = c.positions[c.keypoint(Keypoint::lip_lower_top)].z - pivot_.z;
  if (!(lower_lip_arm_ > 0))
    throw InputError(c.source, 0, "the jaw pivot must lie behind the lower lip (smaller z)");
  for (Keypoint k : kCarried) carried_.emplace_back(k, c.positions[c.keypoint(k)]);
}

double Jaw::angle_for(double lower_lip_drop) const {
  return std::clamp(rig_.jaw_share * lower_lip_drop / lower_lip_arm_, 0.0, rig_.jaw_max_degrees * kDegree);
}

double Jaw::forward_m(double angle) const {
  return std::max(0.0, angle / kDegree - rig_.jaw_forward_from_degrees) * rig_.jaw_forward_mm_per_degree * 1e-3;
}

Imath::V3f Jaw::carry(const Imath::V3f& p, double angle) const {
  return carry(p, std::cos(angle), std::sin(angle), forward_m(angle));
}

Imath::V3f Jaw::carry(const Imath::V3f& p, double c, double s, double forward) const {
  const Imath::V3f r = p - pivot_;
  return pivot_ + Imath::V3f(r.x, static_cast<float>(c * r.y - s * r.z), static_cast<float>(s * r.y + c * r.z + forward));
}

void Jaw::carry_keypoints(const KeypointOffsets& offsets, double angle, KeypointOffsets& delta) const {
  const float share = static_cast<float>(rig_.jaw_share);
  for (const auto& [keypoint, neutral] : carried_)
    delta.add(keypoint, carry(neutral, angle) - neutral - share * offsets[keypoint]);
}

void Jaw::move_vertices(double angle, std::vector<Imath::V3f>& positions) const {
  if (!vertices_) return;
  const double c = std::cos(angle), s = std::sin(angle), forward = forward_m(angle);
  for (int v : *vertices_) positions[v] = carry(character_->positions[v], c, s, forward);
}

namespace {

// The vertices of triangles of `material` that the `jaw` set does not hold: the still teeth or gums.
std::vector<int> still_vertices(const Character& c, std::string_view material) {
  const auto m = std::find(c.materials.begin(), c.materials.end(), material);
  const auto jaw = c.vertex_sets.find("jaw");
  if (m == c.materials.end() || jaw == c.vertex_sets.end()) return {};
  const int index = static_cast<int>(m - c.materials.begin());
  std::vector<bool> used(c.positions.size(), false);
  for (std::size_t t = 0; t < c.triangles.size(); ++t)
    if (c.triangle_material[t] == index)
      for (int v : c.triangles[t]) used[static_cast<std::size_t>(v)] = true;
  for (int v : jaw->second) used[static_cast<std::size_t>(v)] = false;
  std::vector<int> out;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) out.push_back(static_cast<int>(v));
  return out;
}

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// Half the width of the band of teeth, about a keypoint's x, whose edge that keypoint meets: about
// a third of an incisor's width, so the band holds the tooth in front of the keypoint.
constexpr float kContactBand = 0.0015f;
// Tongue tip and ridge lie within this of the midline (the mesh's midline row and its neighbours).
constexpr float kMidline = 0.002f;

}  // namespace

std::optional<UpperTeeth> UpperTeeth::of(const Character& c, const PerformanceRig& rig) {
  const std::vector<int> teeth = still_vertices(c, "teeth");
  if (teeth.empty()) return std::nullopt;
  UpperTeeth out;
  out.lip_ahead_ = static_cast<float>(rig.labiodental_lip_ahead_m);
  constexpr std::pair<Keypoint, Keypoint> lips[] = {{Keypoint::lip_lower_top, Keypoint::lip_lower_bottom},
                                                    {Keypoint::lip_lower_top_l, Keypoint::lip_lower_bottom_l},
                                                    {Keypoint::lip_lower_top_r, Keypoint::lip_lower_bottom_r}};
  for (const auto& [inner, outer] : lips) {
    const float x = c.positions[c.keypoint(inner)].x;
    float lowest = 1e30f;
    for (int v : teeth)
      if (std::abs(c.positions[v].x - x) < kContactBand) lowest = std::min(lowest, c.positions[v].y);
    if (lowest == 1e30f) return std::nullopt;
    // The front of the edge: the foremost band vertex within 0.5 mm of the lowest (the incisal edge's thickness).
    float front = -1e30f;
    for (int v : teeth)
      if (std::abs(c.positions[v].x - x) < kContactBand && c.positions[v].y < lowest + 0.0005f)
        front = std::max(front, c.positions[v].z);
    out.contacts_.push_back({inner, outer, Imath::V3f(x, lowest, front)});
  }
  return out;
}

void UpperTeeth::draw_lower_lip(double amount, const NeutralFace& face, const KeypointOffsets& offsets,
                                KeypointOffsets& delta) const {
  if (amount <= 0) return;
  for (const Contact& k : contacts_) {
    const Imath::V3f now = face.at(k.inner) + offsets[k.inner] + delta[k.inner];
    const Imath::V3f target = k.edge + Imath::V3f(0.0f, 0.0f, lip_ahead_);
    const Imath::V3f move = static_cast<float>(std::min(amount, 1.0)) * (target - now);
    delta.add(k.inner, move);
    delta.add(k.outer, move);
  }
}

std::optional<Tongue> Tongue::of(const Character& c, const PerformanceRig& rig) {
  const auto set = c.vertex_sets.find("tongue");
  if (set == c.vertex_sets.end() || set->second.empty() || !c.pivots.contains("jaw")) return std::nullopt;
  const float mid = c.pivots.at("jaw").x;
  const std::vector<int> gums = still_vertices(c, "gums");
  Tongue t;
  for (int v : set->second)
    if (std::abs(c.positions[v].x - mid) < kMidline && (t.tip_ < 0 || c.positions[v].z > c.positions[t.tip_].z)) t.tip_ = v;
  if (t.tip_ < 0) return std::nullopt;
  // The ridge: the lowest still gum in front of the tip, where the incisors leave the gum.
  float lowest = 1e30f;
  for (int v : gums)
    if (std::abs(c.positions[v].x - mid) < kMidline && c.positions[v].z > c.positions[t.tip_].z && c.positions[v].y < lowest)
      lowest = c.positions[v].y, t.ridge_ = c.positions[v];
  if (lowest == 1e30f) return std::nullopt;
  t.clearance_ = static_cast<float>(rig.tongue_ridge_clearance_m);
  t.low_m_ = static_cast<float>(rig.tongue_low_m);
  const Imath::V3f tip = c.positions[t.tip_];
  const float depth = static_cast<float>(rig.tongue_floor_depth_m);
  for (int v : set->second) {
    const Imath::V3f& p = c.positions[v];
    // The floor of the mouth under the tip stays: the weights fade below the tip's height.
    const float above_floor = smoothstep((p.y - (tip.y - depth)) / depth);
    const float d = (p - tip).length();
    const Weight w{v, above_floor * smoothstep(1.0f - d / static_cast<float>(rig.tongue_tip_reach_m)),
                   above_floor * smoothstep(1.0f - d / static_cast<float>(rig.tongue_low_reach_m))};
    if (w.tip > 0 || w.body > 0) t.weights_.push_back(w);
  }
  return t;
}

Imath::V3f Tongue::tip_target() const { return ridge_ - Imath::V3f(0.0f, clearance_, clearance_); }

Tongue::Motion Tongue::motion(double tip, double low, const std::vector<Imath::V3f>& positions) const {
  return {static_cast<float>(std::min(tip, 1.0)) * (tip_target() - positions[tip_]),
          Imath::V3f(0.0f, -static_cast<float>(std::min(low, 1.0)) * low_m_, 0.0f)};
}

void Tongue::move_vertices(double tip, double low, std::vector<Imath::V3f>& positions) const {
  if (tip <= 0 && low <= 0) return;
  const Motion m = motion(tip, low, positions);
  for (const Weight& w : weights_) positions[w.vertex] += w.tip * m.raise + w.body * m.lower;
}

Imath::V3d front_of(const GazeDirection& d) {
  return {std::sin(d.yaw) * std::cos(d.pitch), std::sin(d.pitch), std::cos(d.yaw) * std::cos(d.pitch)};
}

GazeDirection direction_of(const Imath::V3d& v) { return {std::atan2(v.x, v.z), std::atan2(v.y, std::hypot(v.x, v.z))}; }

std::optional<Imath::V3f> between_the_eyes(const Character& c) {
  if (!c.pivots.contains("eye_l") || !c.pivots.contains("eye_r")) return std::nullopt;
  return 0.5f * (c.pivots.at("eye_l") + c.pivots.at("eye_r"));
}

std::optional<Eyes> Eyes::of(const Character& c, const PerformanceRig& rig) {
  for (const char* set : {"eyeball_l", "eyeball_r"})
    if (!c.vertex_sets.contains(set)) return std::nullopt;
  if (!c.pivots.contains("eye_l") || !c.pivots.contains("eye_r")) return std::nullopt;
  return Eyes(c, rig);
}

Eyes::Eyes(const Character& c, const PerformanceRig& rig) : character_(&c), rig_(rig) {
  for (std::size_t s = 0; s < kFaceSides.size(); ++s) {
    const FaceSide& side = kFaceSides[s];
    Eye& eye = eyes_[s];
    eye.pivot = c.pivots.at(side.left ? "eye_l" : "eye_r");
    eye.vertices = &c.vertex_sets.at(side.left ? "eyeball_l" : "eyeball_r");
    eye.lid_radius = (c.positions[c.keypoint(side.eyelid_upper)] - eye.pivot).length();
  }
}

void Eyes::follow_pitch(double pitch, double blink, KeypointOffsets& delta) const {
  const double shut = std::clamp(blink, 0.0, 1.0);
  for (std::size_t s = 0; s < kFaceSides.size(); ++s) {
    const FaceSide& side = kFaceSides[s];
    // The lid margin rides on the eyeball: its height changes by the arc under it.
    const double arc = eyes_[s].lid_radius * std::sin(pitch);
    const auto move = [&](Keypoint k, double dy) { delta.add(k, Imath::V3f(0.0f, static_cast<float>(dy), 0.0f)); };
    const double upper = rig_.lid_follow_pitch * arc, lower = upper / 3;
    // A shut lid rests on the lower one: the mid keypoint follows as the lower does, the ends (whose
    // lower partners stay) not at all.
    move(side.eyelid_upper, upper + shut * (lower - upper));
    for (Keypoint end : side.eyelid_upper_ends) move(end, (1 - shut) * upper / 2);
    move(side.eyelid_lower, lower);
  }
}

EyeTurns Eyes::turns(const GazeDirection& gaze, double distance) const {
  if (!std::isfinite(distance)) return {gaze, gaze};
  const Imath::V3d fixated = 0.5 * (Imath::V3d(eyes_[0].pivot) + Imath::V3d(eyes_[1].pivot)) + distance * front_of(gaze);
  EyeTurns out;
  // The direction that move_vertices turns the front towards, inverted.
  for (std::size_t s = 0; s < eyes_.size(); ++s) out[s] = direction_of(fixated - Imath::V3d(eyes_[s].pivot));
  return out;
}

void Eyes::move_vertices(const EyeTurns& turns, std::vector<Imath::V3f>& positions) const {
  for (std::size_t s = 0; s < eyes_.size(); ++s) {
    const Eye& eye = eyes_[s];
    const double yaw = turns[s].yaw, pitch = turns[s].pitch;
    if (yaw == 0 && pitch == 0) continue;  // the scan's own positions, not a round trip through the pivot
    const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
    for (int v : *eye.vertices) {
      const Imath::V3f r = character_->positions[v] - eye.pivot;
      // Pitch about x (up positive: the front, +z, goes up), then yaw about y (+x positive).
      const double y1 = cp * r.y + sp * r.z, z1 = -sp * r.y + cp * r.z;
      const double x2 = cy * r.x + sy * z1, z2 = -sy * r.x + cy * z1;
      positions[v] = eye.pivot + Imath::V3f(static_cast<float>(x2), static_cast<float>(y1), static_cast<float>(z2));
    }
  }
}

Head::Head(const Character& c, const PerformanceRig& rig) {
  // The pivot: the top of the neck, behind and below the jaw hinge where the rig has one, else
  // at the chin's height behind the mesh's deepest point (a face mask).
  const Imath::V3f chin = c.positions[c.keypoint(Keypoint::chin)];
  const float mid_x = 0.5f * (c.positions[c.keypoint(Keypoint::eye_corner_l_in)].x +
                              c.positions[c.keypoint(Keypoint::eye_corner_r_in)].x);
  float back = chin.z;
  for (const Imath::V3f& p : c.positions) back = std::min(back, p.z);
  // 2 cm below and behind the hinge: about where the skull sits on the spine.
  constexpr float kBelowHinge = 0.02f;
  pivot_ = c.pivots.contains("jaw") ? Imath::V3f(mid_x, c.pivots.at("jaw").y - kBelowHinge, c.pivots.at("jaw").z - kBelowHinge)
                                    : Imath::V3f(mid_x, chin.y, back);
  const float top = chin.y - static_cast<float>(rig.neck_blend_top_m);
  const float bottom = chin.y - static_cast<float>(rig.neck_blend_bottom_m);
  for (std::size_t v = 0; v < c.positions.size(); ++v) {
    const float y = c.positions[v].y;
    const float u = std::clamp((y - bottom) / (top - bottom), 0.0f, 1.0f);
    const float w = u * u * (3.0f - 2.0f * u);
    if (w > 0) moving_.emplace_back(static_cast<int>(v), w);
  }
}

Imath::V3f Head::view_direction(double pitch, double yaw) {
  // The third row of R (move_vertices), negated: R^T (0, 0, -1) = -(r20, r21, r22).
  const double cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
  return Imath::V3f(static_cast<float>(sy), static_cast<float>(cy * sp), static_cast<float>(-cy * cp));
}

Imath::V3f Head::unturned(const Imath::V3f& point, double pitch, double yaw, double roll) const {
  return pivot_ + Imath::V3f(unturn(Imath::V3d(point - pivot_), pitch, yaw, roll));
}

Imath::V3d Head::unturn(const Imath::V3d& d, double pitch, double yaw, double roll) {
  // R = Rz(roll) Ry(yaw) Rx(pitch) (move_vertices); R^T undoes roll, then yaw, then pitch.
  const double cr = std::cos(roll), sr = std::sin(roll), cy = std::cos(yaw), sy = std::sin(yaw);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const Imath::V3d r1(cr * d.x + sr * d.y, -sr * d.x + cr * d.y, d.z);       // Rz^T
  const Imath::V3d r2(cy * r1.x - sy * r1.z, r1.y, sy * r1.x + cy * r1.z);   // Ry^T
  return {r2.x, cp * r2.y - sp * r2.z, sp * r2.y + cp * r2.z};                // Rx^T
}

void Head::move_vertices(double pitch, double yaw, double roll, std::vector<Imath::V3f>& positions) const {
  if (pitch == 0 && yaw == 0 && roll == 0) return;
  const double cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
  const double cr = std::cos(roll), sr = std::sin(roll);
  // Pitch about x (up positive), then yaw about y (towards +x positive), then roll about z, as
  // one matrix: rotated = R (p - pivot), R = Rz(roll) Ry(yaw) Rx(pitch).
  const auto f = [](double x) { return static_cast<float>(x); };
  const float r00 = f(cr * cy), r01 = f(-cr * sy * sp - sr * cp), r02 = f(cr * sy * cp - sr * sp);
  const float r10 = f(sr * cy), r11 = f(cr * cp - sr * sy * sp), r12 = f(sr * sy * cp + cr * sp);
  const float r20 = f(-sy), r21 = f(-cy * sp), r22 = f(cy * cp);
  for (const auto& [v, w] : moving_) {
    const Imath::V3f r = positions[v] - pivot_;
    const Imath::V3f rotated(r00 * r.x + r01 * r.y + r02 * r.z, r10 * r.x + r11 * r.y + r12 * r.z,
                             r20 * r.x + r21 * r.y + r22 * r.z);
    positions[v] += w * (rotated - r);
  }
}

}  // namespace mien::anim
