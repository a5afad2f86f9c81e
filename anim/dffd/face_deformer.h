#pragma once
// DFFD on a character: the paper's regions (sec. 3.2, eye-brow and mouth, and any more a rig
// defines), each a Sibson coordinate field of its skin vertices over its control points (moving
// keypoints plus fixed auxiliary points), computed once per character in the character's DFFD
// plane; per frame eq. 1 and eq. 2. Where regions overlap, a vertex takes their displacements
// weighted by how deep it lies inside each region's hull, so the weights sum to 1 and fall to 0
// at each hull, keeping the motion continuous.
#include "anim/dffd/sibson_coordinates.h"
#include "anim/face/embedding.h"
#include "anim/face/character.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mien::anim {

class FaceDeformer {
 public:
  explicit FaceDeformer(const Character& character);

  // Eq. 2: the neutral positions plus every region's eq. 1 displacement. `offsets` are by the
  // character's KeypointIndex; offsets for keypoints no region moves are ignored.
  void deform(const KeypointOffsets& offsets, std::vector<Imath::V3f>& positions) const;
  const KeypointIndex& keypoints() const { return index_; }

  // The frontal embedding a region's coordinates were computed in (exposed for tests).
  Imath::V2d embed(const std::string& region, int vertex) const;

 private:
  struct Region {
    std::string name;
    bool opens_mouth;  // moves the lips: embedded with the mouth opened
  };
  struct RegionField;  // a region's Sibson coordinates and shares while the deformer is built
  RegionField build_region(const Character::Region& r);  // also adds r to regions_
  Imath::V2d embed_vertex(bool opens_mouth, int vertex) const;
  // Eqs. 1 and 2 of every region composed into one sparse matrix (rows by vertex, keypoints
  // sorted in each row): row r moves vertex row_vertex_[r] by the sum of weight * offset over its
  // entries, a weight being the sum over regions of the vertex's share of the region times its
  // Sibson coordinate of that keypoint. Auxiliary controls never move, so they have no entries.
  void compose(const std::vector<RegionField>& fields);

  const Character& character_;
  KeypointIndex index_;
  FacePlane plane_;
  // Per vertex, its embedding with the mouth opened and the lip linings unfolded into the
  // opening (see face_deformer.cpp).
  std::vector<Imath::V2d> opened_;
  std::vector<Region> regions_;
  std::vector<int> row_vertex_;
  std::vector<std::uint32_t> row_begin_;  // row r's entries are [row_begin_[r], row_begin_[r + 1])
  std::vector<std::uint16_t> keypoint_;   // KeypointIndex of each entry
  std::vector<float> weight_;
};

}  // namespace mien::anim
