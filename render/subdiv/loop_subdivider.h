#pragma once
// Loop subdivision (OpenSubdiv Far, Sdc::SCHEME_LOOP, boundary VTX_BOUNDARY_EDGE_ONLY).
// The topology is refined once per character and a Far::StencilTable built once; each frame
// only applies the stencils to the control positions.
#include <Imath/ImathVec.h>

#include <memory>
#include <span>
#include <vector>

#include "render/subdiv/mesh.h"

namespace mien::render {

class LoopSubdivider {
 public:
  // level 0 passes the control mesh through unchanged. Throws std::invalid_argument on a bad
  // topology or level outside [0, 6].
  LoopSubdivider(const MeshTopology& control, int level);
  ~LoopSubdivider();
  LoopSubdivider(LoopSubdivider&&) noexcept;
  LoopSubdivider& operator=(LoopSubdivider&&) noexcept;

  int level() const { return level_; }
  // Refined topology: triangles of the finest level; triangle_material inherited from the
  // control face each child descends from; material_names copied.
  const MeshTopology& refined_topology() const { return refined_; }
  // For each refined triangle, the control triangle it descends from.
  const std::vector<int>& control_face_of() const { return control_face_; }

  // Per frame: refined positions from control positions (size control.vertex_count).
  void evaluate(std::span<const Imath::V3f> control_positions,
                std::vector<Imath::V3f>& refined_positions) const;
  // Positions + smooth normals on the refined mesh.
  void evaluate(std::span<const Imath::V3f> control_positions, RefinedFrame& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int level_ = 0;
  int control_vertex_count_ = 0;
  MeshTopology refined_;
  std::vector<int> control_face_;
};

// Reference path without stencils: builds a fresh Far::TopologyRefiner and interpolates with
// Far::PrimvarRefiner level by level. Slow; for tests and validation only.
std::vector<Imath::V3f> refine_positions_reference(const MeshTopology& control, int level,
                                                   std::span<const Imath::V3f> control_positions);

}  // namespace mien::render
