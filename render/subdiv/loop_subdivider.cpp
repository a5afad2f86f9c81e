#include "render/subdiv/loop_subdivider.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mien::render {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

void validate(const MeshTopology& t) {
  if (t.vertex_count <= 0) throw std::invalid_argument("MeshTopology: vertex_count must be > 0");
  if (t.triangles.empty()) throw std::invalid_argument("MeshTopology: no triangles");
  if (t.triangle_material.size() != t.triangles.size())
    throw std::invalid_argument("MeshTopology: triangle_material has " +
                                std::to_string(t.triangle_material.size()) + " entries for " +
                                std::to_string(t.triangles.size()) + " triangles");
  for (std::size_t f = 0; f < t.triangles.size(); ++f) {
    for (int v : t.triangles[f])
      if (v < 0 || v >= t.vertex_count)
        throw std::invalid_argument("MeshTopology: triangle " + std::to_string(f) +
                                    " has vertex index " + std::to_string(v) + " out of range");
    const int m = t.triangle_material[f];
    if (m < 0 || m >= static_cast<int>(t.material_names.size()))
      throw std::invalid_argument("MeshTopology: triangle " + std::to_string(f) +
                                  " has material index " + std::to_string(m) + " out of range");
  }
}

void validate_positions(std::span<const Imath::V3f> positions) {
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Imath::V3f& p = positions[v];
    // Written so that NaN fails too.
    if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate))
    {
      std::ostringstream message;
      message << "vertex " << v << " at (" << p.x << ", " << p.y << ", " << p.z << ") is outside the +-"
              << kMaxCoordinate << " the renderer can trace";
      throw std::invalid_argument(message.str());
    }
  }
}

void smooth_vertex_normals(const MeshTopology& t, const std::vector<Imath::V3f>& p,
                           std::vector<Imath::V3f>& n) {
  n.assign(p.size(), Imath::V3f(0.0f));
  for (const auto& tri : t.triangles) {
    const Imath::V3f& a = p[tri[0]];
    const Imath::V3f& b = p[tri[1]];
    const Imath::V3f& c = p[tri[2]];
    const Imath::V3f fn = (b - a).cross(c - a);  // length = 2*area: area weighting
    n[tri[0]] += fn;
    n[tri[1]] += fn;
    n[tri[2]] += fn;
  }
  for (auto& v : n) {
    const float len = v.length();
    v = len > 0.0f ? v / len : Imath::V3f(0.0f, 0.0f, 1.0f);
  }
}

namespace {

std::unique_ptr<Far::TopologyRefiner> make_refiner(const MeshTopology& t, int level,
                                                   std::vector<int>& verts_per_face,
                                                   std::vector<int>& face_verts) {
  verts_per_face.assign(t.triangles.size(), 3);
  face_verts.clear();
  face_verts.reserve(t.triangles.size() * 3);
  for (const auto& tri : t.triangles) face_verts.insert(face_verts.end(), tri.begin(), tri.end());

  Far::TopologyDescriptor desc;
  desc.numVertices = t.vertex_count;
  desc.numFaces = static_cast<int>(t.triangles.size());
  desc.numVertsPerFace = verts_per_face.data();
  desc.vertIndicesPerFace = face_verts.data();

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc)));
  if (!refiner) throw std::invalid_argument("LoopSubdivider: OpenSubdiv rejected the topology");
  if (level > 0) {
    Far::TopologyRefiner::UniformOptions uniform(level);
    uniform.fullTopologyInLastLevel = true;
    refiner->RefineUniform(uniform);
  }
  return refiner;
}

struct Vertex {
  Imath::V3f p{0.0f};
  void Clear(void* = nullptr) { p = Imath::V3f(0.0f); }
  void AddWithWeight(const Vertex& src, float w) { p += src.p * w; }
};

}  // namespace

struct LoopSubdivider::Impl {
  std::unique_ptr<const Far::StencilTable> stencils;  // null at level 0
};

LoopSubdivider::~LoopSubdivider() = default;
LoopSubdivider::LoopSubdivider(LoopSubdivider&&) noexcept = default;
LoopSubdivider& LoopSubdivider::operator=(LoopSubdivider&&) noexcept = default;

LoopSubdivider::LoopSubdivider(const MeshTopology& control, int level)
    : impl_(std::make_unique<Impl>()), level_(level), control_vertex_count_(control.vertex_count) {
  validate(control);
  if (level < 0 || level > 6)
    throw std::invalid_argument("LoopSubdivider: level " + std::to_string(level) +
                                " outside [0, 6]");
  refined_.material_names = control.material_names;
  if (level == 0) {
    refined_ = control;
    control_face_.resize(control.triangles.size());
    for (std::size_t i = 0; i < control_face_.size(); ++i) control_face_[i] = static_cast<int>(i);
    return;
  }
  std::vector<int> vpf, fv;
  auto refiner = make_refiner(control, level, vpf, fv);

  const Far::TopologyLevel& last = refiner->GetLevel(level);
  refined_.vertex_count = last.GetNumVertices();
  const int nf = last.GetNumFaces();
  refined_.triangles.resize(nf);
  refined_.triangle_material.resize(nf);
  control_face_.resize(nf);
  for (int f = 0; f < nf; ++f) {
    Far::ConstIndexArray v = last.GetFaceVertices(f);
    if (v.size() != 3) throw std::logic_error("LoopSubdivider: non-triangle child face");
    refined_.triangles[f] = {v[0], v[1], v[2]};
    // Walk the face-parent relation back to level 0.
    int parent = f;
    for (int l = level; l >= 1; --l) parent = refiner->GetLevel(l).GetFaceParentFace(parent);
    control_face_[f] = parent;
    refined_.triangle_material[f] = control.triangle_material[parent];
  }

  Far::StencilTableFactory::Options opt;
  opt.generateIntermediateLevels = false;  // finest level only
  opt.generateOffsets = true;
  opt.generateControlVerts = false;
  impl_->stencils.reset(Far::StencilTableFactory::Create(*refiner, opt));
  if (!impl_->stencils || impl_->stencils->GetNumStencils() != refined_.vertex_count)
    throw std::logic_error("LoopSubdivider: stencil table does not cover the finest level");
}

void LoopSubdivider::evaluate(std::span<const Imath::V3f> control,
                              std::vector<Imath::V3f>& out) const {
  if (static_cast<int>(control.size()) != control_vertex_count_)
    throw std::invalid_argument("LoopSubdivider::evaluate: got " + std::to_string(control.size()) +
                                " control positions, topology has " +
                                std::to_string(control_vertex_count_));
  if (!impl_->stencils) {
    out.assign(control.begin(), control.end());
    return;
  }
  const Far::StencilTable& st = *impl_->stencils;
  const int n = st.GetNumStencils();
  out.resize(n);
  const auto& sizes = st.GetSizes();
  const auto& offsets = st.GetOffsets();
  const auto& indices = st.GetControlIndices();
  const auto& weights = st.GetWeights();
  for (int s = 0; s < n; ++s) {
    const int begin = offsets[s];
    const int end = begin + sizes[s];
    float x = 0.0f, y = 0.0f, z = 0.0f;
    for (int k = begin; k < end; ++k) {
      const Imath::V3f& c = control[indices[k]];
      const float w = weights[k];
      x += w * c.x;
      y += w * c.y;
      z += w * c.z;
    }
    out[s] = Imath::V3f(x, y, z);
  }
}

void LoopSubdivider::evaluate(std::span<const Imath::V3f> control, RefinedFrame& out) const {
  evaluate(control, out.positions);
  smooth_vertex_normals(refined_, out.positions, out.normals);
}

std::vector<Imath::V3f> refine_positions_reference(const MeshTopology& control, int level,
                                                   std::span<const Imath::V3f> pos) {
  validate(control);
  if (static_cast<int>(pos.size()) != control.vertex_count)
    throw std::invalid_argument("refine_positions_reference: position count mismatch");
  if (level == 0) return {pos.begin(), pos.end()};
  std::vector<int> vpf, fv;
  auto refiner = make_refiner(control, level, vpf, fv);
  std::vector<Vertex> buf(refiner->GetNumVerticesTotal());
  for (std::size_t i = 0; i < pos.size(); ++i) buf[i].p = pos[i];
  Far::PrimvarRefiner primvar(*refiner);
  Vertex* src = buf.data();
  for (int l = 1; l <= level; ++l) {
    Vertex* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
    primvar.Interpolate(l, src, dst);
    src = dst;
  }
  const int n = refiner->GetLevel(level).GetNumVertices();
  std::vector<Imath::V3f> out(n);
  for (int i = 0; i < n; ++i) out[i] = src[i].p;
  return out;
}

}  // namespace mien::render
