#pragma once
// Where a planned frame looks (anim/timeline/motion.h): the eyes' fixated point, given in the
// turned head's frame, carried back by the head's turn (pitch, yaw, roll: performance.cpp's order).
#include "anim/timeline/performance.h"
#include "anim/timeline/timeline.h"

#include <cmath>

namespace mien::test {

// The head's rotation of a vector: R = Rz(roll) Ry(yaw) Rx(pitch), pitch up turning +z up.
inline Imath::V3d head_turned(const Imath::V3d& r, const anim::FrameState& f) {
  const double cp = std::cos(f.head_pitch), sp = std::sin(f.head_pitch), cy = std::cos(f.head_yaw), sy = std::sin(f.head_yaw);
  const double cr = std::cos(f.head_roll), sr = std::sin(f.head_roll);
  const Imath::V3d p(r.x, cp * r.y + sp * r.z, -sp * r.y + cp * r.z);
  const Imath::V3d y(cy * p.x + sy * p.z, p.y, -sy * p.x + cy * p.z);
  return {cr * y.x - sr * y.y, sr * y.x + cr * y.y, y.z};
}

// The fixated point from between the eyes at rest, in the unturned head's frame; the eyes stand
// `eyes_from_pivot` from the head's pivot (TimelineSettings::eyes_from_head_pivot; none: at it).
inline Imath::V3d fixated_point(const anim::FrameState& f, const Imath::V3d& eyes_from_pivot = Imath::V3d(0.0)) {
  const Imath::V3d in_head = f.gaze_distance * anim::front_of({f.gaze_yaw, f.gaze_pitch});
  return head_turned(in_head + eyes_from_pivot, f) - eyes_from_pivot;
}

// The direction of the fixated point from between the eyes at rest: the line of sight.
inline anim::GazeDirection sight(const anim::FrameState& f, const Imath::V3d& eyes_from_pivot = Imath::V3d(0.0)) {
  return anim::direction_of(fixated_point(f, eyes_from_pivot));
}

}  // namespace mien::test
