#pragma once
// DFFD on a character: the paper's two regions (sec. 3.2, eye-brow and mouth), each a Sibson
// coordinate field of its skin vertices over its control points (moving keypoints plus fixed
// auxiliary points), computed once per character; per frame eq. 1 and eq. 2.
#include "anim/dffd/sibson_coordinates.h"
#include "anim/expression/keypoint_motion.h"
#include "anim/face/character.h"

#include <string>
#include <vector>

namespace mien::anim {

class FaceDeformer {
 public:
  explicit FaceDeformer(const Character& character);

  // Eq. 2: the neutral positions plus every region's eq. 1 displacement. Keypoints absent from
  // `offsets` stay still; offsets for keypoints no region moves are ignored.
  void deform(const KeypointOffsets& offsets, std::vector<Imath::V3f>& positions) const;

  // The frontal embedding a region's coordinates were computed in (exposed for tests).
  Imath::V2d embed(const std::string& region, int vertex) const;

 private:
  struct Region {
    std::string name;
    std::vector<std::string> moving;  // control i < moving.size() is keypoint moving[i]
    std::size_t control_count;
    std::vector<int> vertices;        // the skin vertices this region deforms
    SibsonCoordinates coordinates;
  };
  Region build_region(const Character::Region& r) const;

  const Character& character_;
  // The mouth region is embedded with its lower side pulled down (see face_deformer.cpp).
  std::vector<bool> below_mouth_;
  double mouth_centre_x_ = 0, mouth_half_width_ = 1, mouth_shift_ = 0;
  std::vector<Region> regions_;
};

}  // namespace mien::anim
