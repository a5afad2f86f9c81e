#pragma once
// The lids' seal at a blink (docs/timeline.md, "The pose", step 9a). A blink brings the lid
// keypoints together (eq. 9 with the closure at 1), but DFFD spreads their motion between them,
// so on the ICT head the upper margin sags back between the keypoints and the eyeball shows
// through a slit. The seal turns the upper lid about the eye's pivot, over the eyeball as a lid
// slides, until its margin meets the lower lid's as the camera sees them: both margins are
// measured on each frame's pose, projected along the camera's view direction in the head's frame,
// so the upper lid stops at the lower wherever the expression puts it.
#include "anim/face/character.h"
#include "anim/timeline/performance.h"

#include <Imath/ImathVec.h>

#include <array>
#include <optional>
#include <utility>
#include <vector>

namespace mien::anim {

// The plane the camera sees the face in: `right` and `up` span it, `toward` points at the camera
// (against the view direction). An orthonormal frame.
struct ViewPlane {
  Imath::V3f right, up, toward;
  // For a camera looking along `view` (unit; (0, 0, -1) for a face looking down +z at it), with
  // `right` in the plane of +x and `view`.
  static ViewPlane looking(const Imath::V3f& view);
};

// One eye's lid margins as the camera sees them, in slices across the eye: slice k of n lies at
// k / (n - 1) of the way from the inner to the outer corner keypoint in the view plane, the slices
// lid_seal_slice_mm apart on the neutral face. Heights are metres along `up` from the pivot; a
// slice that cuts no lid triangle of a kind has NaN there. A margin is where the camera sees it:
// the lid's points behind the eyeball's front (the scan's lids dip into the cornea's bulge) do not
// count.
struct LidSlice {
  double across;  // metres along `right` from the pivot
  double upper;   // the upper margin: the lowest seen point of the upper lid (`lid_upper` triangles in front of the pivot)
  double margin_depth;  // the upper margin's distance along `toward` from the pivot
  double top;     // the upper lid's highest point there, where the seal fades out
  double lower;   // the lower margin: the highest seen point of the lower lid (skin below the pivot in the scan, in front of it)
};
class LidMargins {
 public:
  // Empty for a character without the eye's pivot, eyeball set or `lid_upper` set (kFaceSides order).
  static std::optional<LidMargins> of(const Character& c, std::size_t side, const PerformanceRig& rig);
  // The eyeball's front as one view's slices cut it: what slices() tests the lids' points against.
  // Kept between calls on poses that differ in the upper lid alone (the seal's turning passes).
  class EyeballFront;
  // The slices of the pose `positions` (control positions; the lids measured on their limit
  // surface). With `front`, the eyeball's front is cut once and reused while the slices stand where
  // they stood and the upper lid shares no vertex with the eyeball (else it is cut again). Without
  // `lower_lid`, the slices' `lower` stays NaN (the turning passes measure the upper lid alone).
  std::vector<LidSlice> slices(const std::vector<Imath::V3f>& positions, const ViewPlane& view,
                               EyeballFront* front = nullptr, bool lower_lid = true) const;
  // `positions` with the lids' vertices (those of the margins' triangles) moved to their limit
  // positions, as the renderer's subdivision surface shows them.
  std::vector<Imath::V3f> on_limit(const std::vector<Imath::V3f>& positions) const;
  const Imath::V3f& pivot() const { return pivot_; }
  const std::vector<int>& upper_vertices() const { return *upper_; }
  const std::vector<int>& eyeball_vertices() const { return eyeball_vertices_; }  // those of its triangles
  std::size_t slice_count() const { return count_; }

 private:
  struct Triangle {
    int a, b, c;
  };
  // The lids' skin as the renderer shows it: the subdivision surface's limit (Catmull-Clark on a
  // character with polygons, Loop on triangles alone; docs/render.md) pulls a rounded margin back
  // from its control vertices, so the margins are measured on the limit positions of the lid
  // triangles' vertices. Vertex j of lid_vertices_ lies at the sum of stencil_weights_ times
  // control positions stencil_vertices_ over stencil_first_[j] .. stencil_first_[j + 1].
  std::vector<int> lid_vertices_, stencil_first_, stencil_vertices_;
  std::vector<float> stencil_weights_;
  std::size_t upper_vertex_count_ = 0;  // lid_vertices_ begins with the upper lid triangles' vertices
  std::vector<int> eyeball_vertices_;  // those of eyeball_triangles_
  Imath::V3f pivot_;
  const std::vector<int>* upper_ = nullptr;
  int inner_ = -1, outer_ = -1;  // the corner keypoints' vertices
  // The lids' triangles index lid_vertices_, the eyeball's eyeball_vertices_.
  std::vector<Triangle> upper_triangles_, lower_triangles_, eyeball_triangles_;
  std::size_t count_ = 0;
  bool eyeball_apart_from_upper_ = false;  // no eyeball triangle's vertex is in the upper lid
};

class LidSeal {
 public:
  // Empty for a character with neither eye's pivot, eyeball set and `lid_upper` set; an eye
  // without them is left alone.
  static std::optional<LidSeal> of(const Character& c, const PerformanceRig& rig);
  // What the seal adds at `blink` (0..1) to `positions` (the pose after DFFD and the jaw, before
  // the head turns; the eyes turned), for a camera that sees each eye (kFaceSides order) along
  // `views` in the head's frame: vertex (increasing) and offset.
  std::vector<std::pair<int, Imath::V3f>> offsets(double blink, const std::array<Imath::V3f, 2>& views,
                                                  const std::vector<Imath::V3f>& positions) const;
  // Every vertex the seal may move, increasing.
  const std::vector<int>& vertices() const { return vertices_; }
  // One eye (kFaceSides order; nullopt where it has no seal): its margins and the slices of its
  // opening [first, last], where the scan's lids stand apart.
  struct Eye {
    LidMargins margins;
    std::size_t first, last;
    bool eyeball_apart_from_seal;  // no vertex of its eyeball is in vertices()
  };
  const std::optional<Eye>& eye(std::size_t side) const { return eyes_[side]; }

 private:
  // Turns the eye's upper lid (down positive, radians about `right` through the pivot) so that
  // each slice's upper margin reaches its `target` height; adds the motion to `positions`.
  // `front` is kept between the passes (the eye's measure may have cut it already).
  void turn_lid(const Eye& eye, const ViewPlane& view, const std::vector<double>& target, LidMargins::EyeballFront& front,
                std::vector<Imath::V3f>& positions) const;
  std::array<std::optional<Eye>, 2> eyes_;
  std::vector<int> vertices_;
  double overlap_ = 0;
};

}  // namespace mien::anim
