#pragma once
// The time-driven performance beside the speech (docs/timeline.md, "Blinks, gaze and head"):
// seeded stochastic blinks, fixations on the camera with small saccades and looks away at thought
// pauses, and head nods and tilts from the voice's stresses and the emotion. Deterministic: the
// random draws come from a 64-bit Mersenne Twister seeded by the shot's name, turned into numbers
// here rather than by std:: distributions, whose results differ between standard libraries.
#include "anim/lips/lip_track.h"
#include "anim/script/script.h"
#include "anim/timeline/performance.h"

#include <Imath/ImathVec.h>

#include <cstdint>
#include <vector>

namespace mien::anim {

struct Timeline;

// A blink: the lids close from `start`, are shut for the rig's blink_shut_s after `close` and
// open until `end`.
struct Blink {
  double start, shut, open, end;  // start < shut <= open < end
};

// Fills every frame's blink, gaze and head fields. `still` (the script's [still]) keeps the
// head still (a large gaze shift then goes as far as the eyes' range allows); blinks and gaze go on. `lips` tells the vowels (stressed ones draw blinks and nods).
// `camera` (metres from between the eye pivots, in the unturned head's frame) is the point a
// camera fixation looks at: its direction and distance. `eyes_from_pivot`: between the eye
// pivots from the head's pivot (Head), which the head's turn carries the eyes about.
void add_motion(Timeline& timeline, const std::vector<double>& envelope, bool still, const PerformanceRig& rig,
                const LipShapeTable& lips, const Imath::V3d& camera, const Imath::V3d& eyes_from_pivot);

// The shot's blinks in time order (what add_motion samples).
std::vector<Blink> plan_blinks(const Timeline& timeline, const std::vector<double>& envelope, const PerformanceRig& rig,
                               const LipShapeTable& lips, std::uint64_t seed);
// Lid closure of a blink at t: 0 open, 1 shut (fast smoothstep close, slower open).
double blink_closure(const Blink& b, double t);

std::uint64_t shot_seed(const std::string& shot);  // FNV-1a of the name

// Where a script's [gaze] target turns the line of sight (radians from straight ahead in the
// unturned head: yaw towards +x, pitch up): the camera's direction (`camera`, as add_motion's),
// a named direction rig.gaze_named_degrees off straight ahead, a point's direction from between
// the eyes. The eyes turn in the head within rig.gaze_target_max_degrees; the head takes
// head_share of a large shift.
GazeDirection gaze_direction(const GazeTarget& target, const PerformanceRig& rig, const Imath::V3d& camera);
// How far the target lies (metres from between the eyes): the camera its own distance, a named
// direction rig.gaze_named_distance_m, a point its own distance.
double gaze_distance(const GazeTarget& target, const PerformanceRig& rig, const Imath::V3d& camera);
// The head's part of a gaze shift from straight ahead to `gaze` (eye-head coordination after
// Freedman and Sparks 1997, docs/timeline.md): none within rig.gaze_eye_only_degrees of
// amplitude, beyond it rig.gaze_head_slope of the excess, along the shift's direction.
GazeDirection head_share(const GazeDirection& gaze, const PerformanceRig& rig);

}  // namespace mien::anim
