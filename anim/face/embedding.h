#pragma once
// The plane DFFD computes Sibson coordinates in (paper sec. 3.2, Fig. 4). The paper uses the
// frontal (x, y) plane, which suits a face mask. A full head's cheeks turn away from the
// camera and its sides fold onto each other in that plane, so a head may ask for the frontal
// plane wrapped around a vertical cylinder instead: u = R * angle about the head's axis, v = y.
// Near the midline the two agree. docs/animation.md has the derivation of the axis.
#include "anim/face/character.h"

#include <Imath/ImathVec.h>

namespace mien::anim {

class FacePlane {
 public:
  explicit FacePlane(const Character& character);
  // The vertex position (or any point) in the plane.
  Imath::V2d operator()(const Imath::V3f& p) const;
  Imath::V2d at(const Character& c, int vertex) const { return (*this)(c.positions[vertex]); }
  // The unit direction in which the plane sees the surface at p: +z for the frontal plane,
  // horizontally away from the axis for the cylinder.
  Imath::V3f outward(const Imath::V3f& p) const;
  // How far out p lies along outward(p): z for the frontal plane, the distance from the axis
  // for the cylinder. Of two surfaces over one point of the plane, the outer one is deeper.
  double depth(const Imath::V3f& p) const;

 private:
  DffdPlane kind_;
  double axis_x_ = 0, axis_z_ = 0, radius_ = 1;
};

}  // namespace mien::anim
