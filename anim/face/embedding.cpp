#include "anim/face/embedding.h"

#include <cmath>

namespace mien::anim {

FacePlane::FacePlane(const Character& c) : kind_(c.dffd_plane) {
  if (kind_ != DffdPlane::cylinder) return;
  // The axis is vertical, on the midline between the outer eye corners, one radius behind the
  // inner eye corners. R = 1.6 half outer-eye spans: on the ICT-FaceKit head this puts the axis
  // within 3 mm of the centre of the circle through the nose bridge and the two jaw hinges
  // (Multi-PIE landmarks 0, 16 and 27), which is the head's horizontal curvature.
  const Imath::V3f out_l = c.positions[c.keypoint(Keypoint::eye_corner_l_out)];
  const Imath::V3f out_r = c.positions[c.keypoint(Keypoint::eye_corner_r_out)];
  const Imath::V3f in_l = c.positions[c.keypoint(Keypoint::eye_corner_l_in)];
  const Imath::V3f in_r = c.positions[c.keypoint(Keypoint::eye_corner_r_in)];
  radius_ = 1.6 * 0.5 * std::abs(out_l.x - out_r.x);
  axis_x_ = 0.5 * (out_l.x + out_r.x);
  axis_z_ = 0.5 * (in_l.z + in_r.z) - radius_;
}

Imath::V2d FacePlane::operator()(const Imath::V3f& p) const {
  if (kind_ == DffdPlane::frontal) return {p.x, p.y};
  return {radius_ * std::atan2(p.x - axis_x_, p.z - axis_z_), p.y};
}

Imath::V3f FacePlane::outward(const Imath::V3f& p) const {
  if (kind_ == DffdPlane::frontal) return {0.0f, 0.0f, 1.0f};
  const Imath::V3f r(static_cast<float>(p.x - axis_x_), 0.0f, static_cast<float>(p.z - axis_z_));
  return r.length() > 0 ? r.normalized() : Imath::V3f(0.0f, 0.0f, 1.0f);
}

double FacePlane::depth(const Imath::V3f& p) const {
  if (kind_ == DffdPlane::frontal) return p.z;
  return std::hypot(p.x - axis_x_, p.z - axis_z_);
}

}  // namespace mien::anim
