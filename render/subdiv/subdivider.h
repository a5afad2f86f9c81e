#pragma once
// Subdivision surfaces through OpenSubdiv Far. A mesh with any face of more than three sides is
// Catmull-Clark (Sdc::SCHEME_CATMARK, its triangles with TRI_SUB_SMOOTH); an all-triangle mesh
// is Loop. Boundaries VTX_BOUNDARY_EDGE_ONLY. The topology is refined once per character and
// three stencil tables built once: control -> finest-level points, and finest level -> limit
// position and the two limit tangents (Far::PrimvarRefiner::Limit, captured as weights). Each
// frame applies them: the refined vertices lie on the limit surface and carry its normal.
// Refined quads are split into two triangles for tracing. Texture coordinates are face-varying
// (a channel of the refiner, FVAR_LINEAR_CORNERS_ONLY), refined and projected to the limit once.
#include <Imath/ImathVec.h>

#include <memory>
#include <span>
#include <vector>

#include "render/subdiv/mesh.h"

namespace mien::render {

class Subdivider {
 public:
  enum class Scheme { loop, catmull_clark };

  // level 0 passes the control mesh through unchanged (its normals are the area-weighted
  // vertex normals). Throws std::invalid_argument on a bad topology or level outside [0, 6].
  Subdivider(const MeshTopology& control, int level);
  ~Subdivider();
  Subdivider(Subdivider&&) noexcept;
  Subdivider& operator=(Subdivider&&) noexcept;

  int level() const { return level_; }
  Scheme scheme() const { return scheme_; }
  // Refined topology: triangles of the finest level; triangle_material inherited from the
  // control face each child descends from; material_names copied; uvs the finest level's
  // face-varying texture coordinates on the limit surface.
  const MeshTopology& refined_topology() const { return refined_; }
  // For each refined triangle, the control polygon it descends from (a triangle index when the
  // control topology has no polygon_sizes).
  const std::vector<int>& control_face_of() const { return control_face_; }

  // Per frame: refined (limit) positions from control positions (size control.vertex_count).
  // One frame at a time per Subdivider (it keeps the finest level's points between the calls).
  void evaluate(std::span<const Imath::V3f> control_positions,
                std::vector<Imath::V3f>& refined_positions) const;
  // Positions + limit-surface normals on the refined mesh.
  void evaluate(std::span<const Imath::V3f> control_positions, RefinedFrame& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int level_ = 0;
  Scheme scheme_ = Scheme::loop;
  int control_vertex_count_ = 0;
  MeshTopology refined_;
  std::vector<int> control_face_;
};

// Reference path without stencils: builds a fresh Far::TopologyRefiner, interpolates with
// Far::PrimvarRefiner level by level and projects the finest level to the limit. Slow; for
// tests and validation only.
std::vector<Imath::V3f> refine_positions_reference(const MeshTopology& control, int level,
                                                   std::span<const Imath::V3f> control_positions);

}  // namespace mien::render
