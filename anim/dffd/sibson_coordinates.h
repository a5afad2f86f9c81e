#pragma once
// Dirichlet free-form deformation (paper sec. 3.2). Each deformed point p gets Sibson (natural
// neighbour) coordinates u_i with respect to the control points of its Voronoi neighbourhood,
// computed once; a frame's displacement is then eq. 1, ΔP = Σ u_i ΔP_i, and eq. 2, P' = P + ΔP.
#include <Imath/ImathVec.h>

#include <span>
#include <vector>

namespace mien::anim {

// Sibson coordinates of many points in one planar embedding, stored row by row (CSR).
class SibsonCoordinates {
 public:
  // Points outside the control points' convex hull get an empty row: DFFD leaves them still.
  // Control points must be distinct in the embedding.
  SibsonCoordinates(std::span<const Imath::V2d> control_points, std::span<const Imath::V2d> points);

  // Eq. 1: adds Σ_i u_i ΔP_i to displacement[p] for every point p.
  void accumulate(std::span<const Imath::V3f> control_displacement,
                  std::span<Imath::V3f> displacement) const;

  std::size_t point_count() const { return row_begin_.size() - 1; }
  std::size_t control_count() const { return control_count_; }
  // The neighbours and weights of one point (weights sum to 1 when the row is not empty).
  std::span<const int> neighbours(std::size_t point) const;
  std::span<const double> weights(std::size_t point) const;

 private:
  std::size_t control_count_;
  std::vector<std::size_t> row_begin_;
  std::vector<int> neighbour_;
  std::vector<double> weight_;
};

}  // namespace mien::anim
