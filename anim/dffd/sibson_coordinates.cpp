#include "anim/dffd/sibson_coordinates.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/natural_neighbor_coordinates_2.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace mien::anim {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using DataStructure =
    CGAL::Triangulation_data_structure_2<VertexBase, CGAL::Triangulation_face_base_2<Kernel>>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, DataStructure>;

}  // namespace

SibsonCoordinates::SibsonCoordinates(std::span<const Imath::V2d> control_points,
                                     std::span<const Imath::V2d> points)
    : control_count_(control_points.size()) {
  std::vector<std::pair<Kernel::Point_2, int>> sites;
  sites.reserve(control_points.size());
  for (std::size_t i = 0; i < control_points.size(); ++i)
    sites.emplace_back(Kernel::Point_2(control_points[i].x, control_points[i].y), static_cast<int>(i));
  Delaunay triangulation(sites.begin(), sites.end());
  if (triangulation.number_of_vertices() != control_points.size())
    throw std::invalid_argument("DFFD: " + std::to_string(control_points.size() -
                                                         triangulation.number_of_vertices()) +
                                " control points coincide in the embedding");
  if (triangulation.dimension() != 2)
    throw std::invalid_argument("DFFD: control points are collinear");

  row_begin_.reserve(points.size() + 1);
  row_begin_.push_back(0);
  std::vector<std::pair<int, double>> row;
  Delaunay::Face_handle hint;
  for (const Imath::V2d& p : points) {
    row.clear();
    const Kernel::Point_2 query(p.x, p.y);
    const auto to_index = [](const std::pair<Delaunay::Vertex_handle, Kernel::FT>& neighbour) {
      return std::pair<int, double>(neighbour.first->info(), neighbour.second);
    };
    const auto result = CGAL::natural_neighbor_coordinates_2(triangulation, query,
                                                             std::back_inserter(row), to_index, hint);
    if (result.third && result.second > 0) {
      // CGAL returns unnormalised areas and their sum; eq. 1 wants u_i that sum to 1.
      for (const auto& [control, area] : row) {
        neighbour_.push_back(control);
        weight_.push_back(area / result.second);
      }
    }
    row_begin_.push_back(neighbour_.size());
  }
}

void SibsonCoordinates::accumulate(std::span<const Imath::V3f> control_displacement,
                                   std::span<Imath::V3f> displacement) const {
  for (std::size_t p = 0; p + 1 < row_begin_.size(); ++p) {
    Imath::V3d sum(0.0);
    for (std::size_t k = row_begin_[p]; k < row_begin_[p + 1]; ++k)
      sum += Imath::V3d(control_displacement[neighbour_[k]]) * weight_[k];
    displacement[p] += Imath::V3f(sum);
  }
}

std::span<const int> SibsonCoordinates::neighbours(std::size_t point) const {
  return std::span<const int>(neighbour_).subspan(row_begin_[point],
                                                  row_begin_[point + 1] - row_begin_[point]);
}

std::span<const double> SibsonCoordinates::weights(std::size_t point) const {
  return std::span<const double>(weight_).subspan(row_begin_[point],
                                                  row_begin_[point + 1] - row_begin_[point]);
}

}  // namespace mien::anim
