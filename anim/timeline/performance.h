#pragma once
// What the pose adds to the paper's equations (docs/timeline.md, "The pose"): lips closed at
// rest on a head scanned with them parted, and a jaw that rotates about the rig's hinge,
// carrying the lower teeth, gums and tongue rigidly and the chin and lower lip through their
// keypoints. The values are anim/timeline/data/performance.json's.
#include "anim/base/emotion.h"
#include "anim/expression/keypoint_motion.h"
#include "anim/face/character.h"

#include <Imath/ImathVec.h>

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

namespace mien::anim {

// A direction from the eyes (radians from straight ahead, +z: yaw towards +x, pitch up), as the
// eyes' rotation, pitch about x then yaw about y, turns the front towards (sin yaw cos pitch,
// sin pitch, cos yaw cos pitch).
struct GazeDirection {
  double yaw = 0, pitch = 0;
};
// The unit vector a direction points along, and the direction a vector points along.
Imath::V3d front_of(const GazeDirection& d);
GazeDirection direction_of(const Imath::V3d& v);
// Each eye's own turn in the head, kFaceSides order (left, right).
using EyeTurns = std::array<GazeDirection, 2>;

struct PerformanceRig {
  double rest_closure_lower_share;  // share of the neutral lip gap the lower lip closes
  double jaw_share;                 // share of the lower lip's drop the jaw's rotation carries
  double jaw_max_degrees;
  double jaw_forward_from_degrees, jaw_forward_mm_per_degree;
  // Blinks, gaze and head (motion.h); each field is performance.json's entry of that name.
  double blink_gap_min_s, blink_gap_mean_s, blink_clause_end_chance;
  double blink_duration_min_s, blink_duration_max_s, blink_close_share, blink_shut_s, blink_stress_envelope;
  double gaze_fixation_min_s, gaze_fixation_max_s, gaze_saccade_mean_degrees, gaze_saccade_max_degrees;
  double gaze_saccade_ms_per_degree, gaze_saccade_base_ms, gaze_away_degrees;
  double lid_follow_pitch;
  std::array<double, kEmotionCount> head_emotion_degrees;  // by Emotion
  double head_nod_degrees, head_nod_s, head_nod_gap_min_s, head_drift_degrees;
  double neck_blend_top_m, neck_blend_bottom_m;  // head_neck_blend_m
  // f, v and the tongue (UpperTeeth, Tongue); each field is performance.json's entry of that name.
  double labiodental_lip_ahead_m;
  double tongue_tip_reach_m, tongue_floor_depth_m, tongue_ridge_clearance_m, tongue_low_m, tongue_low_reach_m;
  double gaze_named_degrees, gaze_target_max_degrees;  // the script's [gaze] targets (motion.h)
  // The head's part in a large gaze shift (motion.h, head_share).
  double gaze_eye_only_degrees, gaze_head_slope, gaze_head_lag_s, gaze_head_base_ms, gaze_head_ms_per_degree;
  double lid_seal_slice_mm, lid_seal_overlap_mm, lid_seal_opening_mm;  // the lids' seal (lid_seal.h)
  // How far the fixated point lies (metres from between the eye pivots; vergence, motion.h): the
  // camera where the shot gives none, the named [gaze] targets, the looks away.
  double gaze_camera_distance_m, gaze_named_distance_m, gaze_away_distance_m;
};
// Throws InputError naming the file and the field.
PerformanceRig load_performance_rig(const std::filesystem::path& file);
PerformanceRig load_default_performance_rig();  // anim/timeline/data/performance.json under data_path()

// Offsets that bring the neutral inner lips together, each pair (mid, left, right) meeting
// where the lower lip has covered rest_closure_lower_share of their 3D gap; each outer lip
// keypoint moves with its inner one, and the followers follow.
KeypointOffsets rest_closure(const NeutralFace& face, const std::vector<KeypointFollow>& follows,
                             const PerformanceRig& rig);

// The jaw: a rotation about the x axis through the rig's `jaw` pivot (opening = positive
// angle: the chin goes down and back) plus a forward slide on wide openings.
class Jaw {
 public:
  // Empty when the character has no `jaw` pivot: its lips and chin then move by the
  // equations alone and nothing moves rigidly.
  static std::optional<Jaw> of(const Character& c, const PerformanceRig& rig);

  // The angle (radians) whose arc at the neutral inner lower lip is jaw_share of `lower_lip_drop`
  // (metres, down positive), within [0, jaw_max_degrees].
  double angle_for(double lower_lip_drop) const;
  // Where the jaw carries a neutral point at `angle`.
  Imath::V3f carry(const Imath::V3f& p, double angle) const;
  // Replaces jaw_share of each carried keypoint's offset (chin and lower lip) by the jaw's
  // motion at `angle`: `delta` gets what must be added to `offsets`.
  void carry_keypoints(const KeypointOffsets& offsets, double angle, KeypointOffsets& delta) const;
  // Moves the jaw's vertex set (lower teeth, gums, tongue) rigidly.
  void move_vertices(double angle, std::vector<Imath::V3f>& positions) const;
  // carry(p, angle) = pivot + Rx(angle) (p - pivot) + (0, 0, forward_m(angle)).
  const Imath::V3f& pivot() const { return pivot_; }
  double forward_m(double angle) const;

 private:
  Jaw(const Character& c, const PerformanceRig& rig);
  Imath::V3f carry(const Imath::V3f& p, double cos_angle, double sin_angle, double forward) const;
  const Character* character_;
  const std::vector<int>* vertices_ = nullptr;  // the `jaw` set, where the rig has one
  PerformanceRig rig_;
  Imath::V3f pivot_;
  float lower_lip_arm_;  // z distance from the pivot to the neutral inner lower lip
  std::vector<std::pair<Keypoint, Imath::V3f>> carried_;  // keypoint, neutral position
};

// The upper incisors' edge, where f and v bring the inner lower lip: for each inner lower-lip
// keypoint (mid, left, right) the lowest point of the still teeth (the `teeth` material outside
// the `jaw` set) within 1.5 mm of its x, at the teeth's front there, labiodental_lip_ahead_m in
// front of it.
class UpperTeeth {
 public:
  // Empty for a character without a `jaw` set or without teeth outside it.
  static std::optional<UpperTeeth> of(const Character& c, const PerformanceRig& rig);
  // Adds to `delta` what takes each inner lower-lip keypoint `amount` (0..1) of the way from where
  // `offsets + delta` put it to its contact point; its outer keypoint moves with it.
  void draw_lower_lip(double amount, const NeutralFace& face, const KeypointOffsets& offsets, KeypointOffsets& delta) const;
  struct Contact {
    Keypoint inner, outer;
    Imath::V3f edge;  // the front of the incisal edge before the inner keypoint
  };
  const std::vector<Contact>& contacts() const { return contacts_; }

 private:
  std::vector<Contact> contacts_;
  float lip_ahead_;  // labiodental_lip_ahead_m
};

// The tongue: its tip rises to the alveolar ridge (the lowest point of the still gums, the `gums`
// material outside the `jaw` set, on the midline in front of the tip), and its body lowers, on top of the jaw's
// motion. Empty for a character without a `tongue` set, a jaw pivot or still gums.
class Tongue {
 public:
  static std::optional<Tongue> of(const Character& c, const PerformanceRig& rig);
  // After the jaw has moved `positions`: the tip goes `tip` (0..1) of the way to the ridge (less
  // tongue_ridge_clearance_m), bending the front tongue_tip_reach_m; the body lowers by `low`
  // (0..1) of tongue_low_m.
  void move_vertices(double tip, double low, std::vector<Imath::V3f>& positions) const;
  // The two translations move_vertices weighs per vertex, for `positions` after the jaw: the
  // tip's raise and the body's lowering (an exporter's morph targets are these per unit weight).
  struct Motion {
    Imath::V3f raise, lower;
  };
  Motion motion(double tip, double low, const std::vector<Imath::V3f>& positions) const;
  int tip() const { return tip_; }  // the tongue set's frontmost vertex on the midline
  const Imath::V3f& ridge() const { return ridge_; }
  Imath::V3f tip_target() const;
  struct Weight {
    int vertex;
    float tip, body;  // shares of the tip's raise and of the body's lowering
  };
  const std::vector<Weight>& weights() const { return weights_; }

 private:
  int tip_ = -1;
  Imath::V3f ridge_{0.0f};
  float clearance_ = 0, low_m_ = 0;
  std::vector<Weight> weights_;
};

// The midpoint of the eye pivots, whence the gaze is measured; none without both pivots.
std::optional<Imath::V3f> between_the_eyes(const Character& c);

// The eyes: each eyeball's vertex set rotates about its pivot (pitch about x, then yaw about y),
// and the upper lids follow the pitch. Empty for a character without both eye pivots.
class Eyes {
 public:
  static std::optional<Eyes> of(const Character& c, const PerformanceRig& rig);
  // Lid keypoint offsets that follow a pitch (radians, up positive). As `blink` (0..1) shuts
  // the lids, the upper lid's share eases to the lower lid's, so the margins meet at any pitch.
  void follow_pitch(double pitch, double blink, KeypointOffsets& delta) const;
  // Each eye's turn towards the point the eyes fixate, `distance` metres from the midpoint of the
  // pivots along `gaze` (vergence): each line of sight, from its pivot along its turned front,
  // passes through that point. An infinite distance turns both eyes by `gaze` (parallel).
  EyeTurns turns(const GazeDirection& gaze, double distance) const;
  void move_vertices(const EyeTurns& turns, std::vector<Imath::V3f>& positions) const;

 private:
  Eyes(const Character& c, const PerformanceRig& rig);
  const Character* character_;
  PerformanceRig rig_;
  struct Eye {
    Imath::V3f pivot;
    const std::vector<int>* vertices;  // the eyeball's set
    float lid_radius;                  // from the pivot to the neutral upper-lid keypoint
  };
  std::array<Eye, 2> eyes_;  // by kFaceSides
};

// The head: a rigid rotation (pitch about x, yaw about y, roll about z, applied in that order)
// about a pivot at the top of the neck, fading out down the neck (neck_blend_*).
class Head {
 public:
  Head(const Character& c, const PerformanceRig& rig);
  void move_vertices(double pitch, double yaw, double roll, std::vector<Imath::V3f>& positions) const;
  // The camera's view direction (-z) in the frame of the head turned so: R^T (0, 0, -1), which
  // the roll (about z, applied last) leaves alone.
  static Imath::V3f view_direction(double pitch, double yaw);
  // A point fixed in the world (a camera's) in the frame of the head before it turns so: the
  // pivot plus R^T (point - pivot), R move_vertices's rotation (the head's rigid part, weight 1).
  Imath::V3f unturned(const Imath::V3f& point, double pitch, double yaw, double roll) const;
  // R^T v: a vector fixed in the world (an offset from the pivot) in the frame of the head turned so.
  static Imath::V3d unturn(const Imath::V3d& v, double pitch, double yaw, double roll);
  const Imath::V3f& pivot() const { return pivot_; }
  // The vertices the head moves, each with its weight w: p + w (rotated(p) - p).
  const std::vector<std::pair<int, float>>& moving() const { return moving_; }

 private:
  Imath::V3f pivot_;
  std::vector<std::pair<int, float>> moving_;  // vertex, weight (> 0)
};

}  // namespace mien::anim
