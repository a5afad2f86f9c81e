#pragma once
// ARKit's 52 blendshape weights per frame from the timeline (docs/exports.md): the mapping from
// simplified AUs, lips, jaw, blink and gaze is anim/exporters/data/arkit_mapping.json. Written
// as CSV in the column layout of Live Link Face takes and as JSON.
#include "anim/expression/keypoint_motion.h"
#include "anim/lips/lip_track.h"
#include "anim/timeline/timeline.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace mien::anim {

inline constexpr std::size_t kArkitShapeCount = 52;

class ArkitMapping {
 public:
  // Throws InputError naming the file: not 52 shapes, an unknown signal, a repeated name.
  // `lips` gives the range of the mouth signals (Table 2's widest and roundest shapes).
  static ArkitMapping load(const std::filesystem::path& file, const LipShapeTable& lips);
  // anim/exporters/data/arkit_mapping.json under data_path().
  static ArkitMapping load_default(const LipShapeTable& lips);

  // The frame's weights in Live Link Face column order, each in [0, 1]. `rig` is the expression
  // rig the pose used (its mouth_open_gain and eye_close_gain), `eyes` each eye's turn in it
  // (FaceAnimator::eye_turns: the eyes converge on what they fixate).
  std::array<double, kArkitShapeCount> weights(const FrameState& frame, const ExpressionRig& rig, const EyeTurns& eyes) const;
  const std::string& name(std::size_t shape) const { return shapes_[shape].name; }      // "eyeBlinkLeft"
  const std::string& column(std::size_t shape) const { return shapes_[shape].column; }  // "EyeBlinkLeft"
  std::size_t index(const std::string& name) const;  // throws std::out_of_range

 private:
  struct Term {
    int signal;
    double gain;
  };
  struct Shape {
    std::string name, column;
    std::vector<Term> terms;
  };
  std::vector<Shape> shapes_;
  double gaze_full_ = 0;  // radians at which a gaze signal reaches 1
  // The lip table's widest opening (Table 2's a), rest and roundest (u) rounding.
  double widest_open_ = 0, rest_rad_ = 0, roundest_rad_ = 0;
};

// Live Link Face's take CSV: Timecode (HH:MM:SS:FF.mmm at the shot's rate), BlendShapeCount
// (61), the 52 weights, then HeadYaw, HeadPitch, HeadRoll, LeftEyeYaw, LeftEyePitch,
// LeftEyeRoll, RightEyeYaw, RightEyePitch, RightEyeRoll in radians. One row per frame. `animator`
// poses the timeline's character: its expression rig and each eye's turn.
void write_arkit_csv(const Timeline& timeline, const FaceAnimator& animator, const ArkitMapping& mapping,
                     const std::filesystem::path& file);
// The same as JSON: {"fps", "names": [52], "frames": [{"frame", "t", "weights": [52], "head": {...},
// "eyes": {"left": {"yaw", "pitch"}, "right": {...}}}]}.
void write_arkit_json(const Timeline& timeline, const FaceAnimator& animator, const ArkitMapping& mapping,
                      const std::filesystem::path& file);

}  // namespace mien::anim
