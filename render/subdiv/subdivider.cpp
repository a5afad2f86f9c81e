#include "render/subdiv/subdivider.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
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
  const bool has_uvs = !t.triangle_uvs.empty();
  if (has_uvs && t.triangle_uvs.size() != t.triangles.size())
    throw std::invalid_argument("MeshTopology: triangle_uvs has " + std::to_string(t.triangle_uvs.size()) +
                                " entries for " + std::to_string(t.triangles.size()) + " triangles");
  for (std::size_t f = 0; f < t.triangle_uvs.size(); ++f)
    for (int uv : t.triangle_uvs[f])
      if (uv < 0 || uv >= static_cast<int>(t.uvs.size()))
        throw std::invalid_argument("MeshTopology: triangle " + std::to_string(f) + " has texture coordinate index " +
                                    std::to_string(uv) + " out of range");
  std::size_t first = 0;
  for (std::size_t p = 0; p < t.polygon_sizes.size(); ++p) {
    const int n = t.polygon_sizes[p];
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("MeshTopology: polygon " + std::to_string(p) + " " + why);
    };
    if (n < 3) throw bad("has fewer than 3 sides");
    if (first + n - 2 > t.triangles.size()) throw bad("runs past the last triangle");
    for (std::size_t k = first + 1; k < first + n - 2; ++k)
      if (t.triangles[k][0] != t.triangles[first][0] || t.triangles[k][1] != t.triangles[k - 1][2] ||
          t.triangle_material[k] != t.triangle_material[first] ||
          (has_uvs && (t.triangle_uvs[k][0] != t.triangle_uvs[first][0] || t.triangle_uvs[k][1] != t.triangle_uvs[k - 1][2])))
        throw bad("is not the fan of its triangles");
    first += n - 2;
  }
  if (!t.polygon_sizes.empty() && first != t.triangles.size())
    throw std::invalid_argument("MeshTopology: polygon_sizes cover " + std::to_string(first) + " of " +
                                std::to_string(t.triangles.size()) + " triangles");
}

PolygonList polygons_of(const MeshTopology& t) {
  PolygonList out;
  if (t.polygon_sizes.empty()) {
    out.sizes.assign(t.triangles.size(), 3);
    for (std::size_t f = 0; f < t.triangles.size(); ++f) {
      out.vertices.insert(out.vertices.end(), t.triangles[f].begin(), t.triangles[f].end());
      if (!t.triangle_uvs.empty()) out.uvs.insert(out.uvs.end(), t.triangle_uvs[f].begin(), t.triangle_uvs[f].end());
      out.first_triangle.push_back(static_cast<int>(f));
    }
    return out;
  }
  out.sizes = t.polygon_sizes;
  int first = 0;
  for (int n : t.polygon_sizes) {
    out.first_triangle.push_back(first);
    out.vertices.insert(out.vertices.end(), t.triangles[first].begin(), t.triangles[first].end());
    for (int k = first + 1; k < first + n - 2; ++k) out.vertices.push_back(t.triangles[k][2]);
    if (!t.triangle_uvs.empty()) {
      out.uvs.insert(out.uvs.end(), t.triangle_uvs[first].begin(), t.triangle_uvs[first].end());
      for (int k = first + 1; k < first + n - 2; ++k) out.uvs.push_back(t.triangle_uvs[k][2]);
    }
    first += n - 2;
  }
  return out;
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

Subdivider::Scheme scheme_of(const PolygonList& polygons) {
  return std::any_of(polygons.sizes.begin(), polygons.sizes.end(), [](int n) { return n > 3; })
             ? Subdivider::Scheme::catmull_clark
             : Subdivider::Scheme::loop;
}

std::unique_ptr<Far::TopologyRefiner> make_refiner(const MeshTopology& t, const PolygonList& polygons,
                                                   int level) {
  Far::TopologyDescriptor desc;
  desc.numVertices = t.vertex_count;
  desc.numFaces = static_cast<int>(polygons.sizes.size());
  desc.numVertsPerFace = polygons.sizes.data();
  desc.vertIndicesPerFace = polygons.vertices.data();
  // The texture coordinates as face-varying channel 0.
  Far::TopologyDescriptor::FVarChannel uv_channel;
  if (!t.uvs.empty()) {
    uv_channel.numValues = static_cast<int>(t.uvs.size());
    uv_channel.valueIndices = polygons.uvs.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &uv_channel;
  }

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  // Smooth UVs inside each UV island and along its borders, with the island's corners pinned:
  // OpenSubdiv's default (Blender's "keep corners"), so a seam stays where it was modelled and a
  // map painted on the control mesh's layout lands on the same skin.
  sdc.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_CORNERS_ONLY);
  // Catmull-Clark's triangles with the smoother weights (Loop-like), so a mixed mesh's triangles
  // do not pucker.
  sdc.SetTriangleSubdivision(Sdc::Options::TRI_SUB_SMOOTH);
  const Sdc::SchemeType type =
      scheme_of(polygons) == Subdivider::Scheme::catmull_clark ? Sdc::SCHEME_CATMARK : Sdc::SCHEME_LOOP;
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(type, sdc)));
  if (!refiner) throw std::invalid_argument("Subdivider: OpenSubdiv rejected the topology");
  if (level > 0) {
    Far::TopologyRefiner::UniformOptions uniform(level);
    uniform.fullTopologyInLastLevel = true;  // PrimvarRefiner::Limit needs the last level's rings
    refiner->RefineUniform(uniform);
  }
  return refiner;
}

struct Vertex {
  Imath::V3f p{0.0f};
  void Clear(void* = nullptr) { p = Imath::V3f(0.0f); }
  void AddWithWeight(const Vertex& src, float w) { p += src.p * w; }
};

struct TexCoord {
  Imath::V2f uv{0.0f};
  void Clear(void* = nullptr) { uv = Imath::V2f(0.0f); }
  void AddWithWeight(const TexCoord& src, float w) { uv += src.uv * w; }
};

// The texture coordinates of the finest level on the limit surface (face-varying channel 0):
// refined level by level, then projected. Fixed per character, so computed once.
std::vector<Imath::V2f> limit_uvs(const Far::TopologyRefiner& refiner, const std::vector<Imath::V2f>& control) {
  const int level = refiner.GetMaxLevel();
  std::vector<TexCoord> buf(static_cast<std::size_t>(refiner.GetNumFVarValuesTotal(0)));
  for (std::size_t i = 0; i < control.size(); ++i) buf[i].uv = control[i];
  const Far::PrimvarRefiner primvar(refiner);
  TexCoord* src = buf.data();
  for (int l = 1; l <= level; ++l) {
    TexCoord* dst = src + refiner.GetLevel(l - 1).GetNumFVarValues(0);
    primvar.InterpolateFaceVarying(l, src, dst);
    src = dst;
  }
  std::vector<TexCoord> limit(static_cast<std::size_t>(refiner.GetLevel(level).GetNumFVarValues(0)));
  primvar.LimitFaceVarying(src, limit);
  std::vector<Imath::V2f> out(limit.size());
  for (std::size_t i = 0; i < limit.size(); ++i) out[i] = limit[i].uv;
  return out;
}

// A linear combination of finest-level points, built by running PrimvarRefiner::Limit on unit
// rows: the limit position and tangents as weights, once per topology.
struct WeightRow {
  std::vector<std::pair<int, float>> terms;
  void Clear(void* = nullptr) { terms.clear(); }
  void AddWithWeight(const WeightRow& src, float w) {
    for (const auto& [i, x] : src.terms) terms.emplace_back(i, x * w);
  }
};

// Compressed rows: row r's terms are [offsets[r], offsets[r + 1]).
struct SparseRows {
  std::vector<int> offsets{0};
  std::vector<int> indices;
  std::vector<float> weights;
  void add(const WeightRow& row) {
    for (const auto& [i, w] : row.terms) {
      indices.push_back(i);
      weights.push_back(w);
    }
    offsets.push_back(static_cast<int>(indices.size()));
  }
  Imath::V3f apply(int r, std::span<const Imath::V3f> points) const {
    float x = 0.0f, y = 0.0f, z = 0.0f;
    for (int k = offsets[r]; k < offsets[r + 1]; ++k) {
      const Imath::V3f& c = points[indices[k]];
      const float w = weights[k];
      x += w * c.x;
      y += w * c.y;
      z += w * c.z;
    }
    return {x, y, z};
  }
};

}  // namespace

struct Subdivider::Impl {
  // control -> finest level; null at level 0. The float template itself: the Far::StencilTable
  // wrapper's Create static_casts the StencilTableReal<float> it made to StencilTable, a type
  // the object never was (UBSan's vptr check reports it on every use).
  std::unique_ptr<const Far::StencilTableReal<float>> stencils;
  SparseRows limit, tangent_u, tangent_v;             // finest level -> limit
  mutable std::vector<Imath::V3f> finest;             // evaluate()'s finest-level points
};

Subdivider::~Subdivider() = default;
Subdivider::Subdivider(Subdivider&&) noexcept = default;
Subdivider& Subdivider::operator=(Subdivider&&) noexcept = default;

Subdivider::Subdivider(const MeshTopology& control, int level)
    : impl_(std::make_unique<Impl>()), level_(level), control_vertex_count_(control.vertex_count) {
  validate(control);
  if (level < 0 || level > 6)
    throw std::invalid_argument("Subdivider: level " + std::to_string(level) + " outside [0, 6]");
  const PolygonList polygons = polygons_of(control);
  scheme_ = scheme_of(polygons);
  refined_.material_names = control.material_names;
  if (level == 0) {
    refined_ = control;
    refined_.polygon_sizes.clear();
    control_face_.resize(control.triangles.size());
    for (std::size_t i = 0; i < control_face_.size(); ++i) control_face_[i] = static_cast<int>(i);
    return;
  }
  auto refiner = make_refiner(control, polygons, level);

  const Far::TopologyLevel& last = refiner->GetLevel(level);
  refined_.vertex_count = last.GetNumVertices();
  const int nf = last.GetNumFaces();
  refined_.triangles.reserve(2 * static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    Far::ConstIndexArray v = last.GetFaceVertices(f);
    // Walk the face-parent relation back to level 0.
    int parent = f;
    for (int l = level; l >= 1; --l) parent = refiner->GetLevel(l).GetFaceParentFace(parent);
    const int material = control.triangle_material[polygons.first_triangle[parent]];
    for (int k = 1; k + 1 < v.size(); ++k) {  // a Loop triangle, or a Catmull-Clark quad's two
      refined_.triangles.push_back({v[0], v[k], v[k + 1]});
      if (!control.uvs.empty()) {
        Far::ConstIndexArray uv = last.GetFaceFVarValues(f, 0);
        refined_.triangle_uvs.push_back({uv[0], uv[k], uv[k + 1]});
      }
      refined_.triangle_material.push_back(material);
      control_face_.push_back(parent);
    }
  }

  if (!control.uvs.empty()) refined_.uvs = limit_uvs(*refiner, control.uvs);

  Far::StencilTableFactoryReal<float>::Options opt;
  opt.generateIntermediateLevels = false;  // finest level only
  opt.generateOffsets = true;
  opt.generateControlVerts = false;
  impl_->stencils.reset(Far::StencilTableFactoryReal<float>::Create(*refiner, opt));
  if (!impl_->stencils || impl_->stencils->GetNumStencils() != refined_.vertex_count)
    throw std::logic_error("Subdivider: stencil table does not cover the finest level");

  const int n = refined_.vertex_count;
  std::vector<WeightRow> unit(n), position(n), du(n), dv(n);
  for (int i = 0; i < n; ++i) unit[i].terms = {{i, 1.0f}};
  Far::PrimvarRefiner(*refiner).Limit(unit, position, du, dv);
  for (int i = 0; i < n; ++i) {
    impl_->limit.add(position[i]);
    impl_->tangent_u.add(du[i]);
    impl_->tangent_v.add(dv[i]);
  }
}
void Subdivider::evaluate(std::span<const Imath::V3f> control, std::vector<Imath::V3f>& out) const {
  if (static_cast<int>(control.size()) != control_vertex_count_)
    throw std::invalid_argument("Subdivider::evaluate: got " + std::to_string(control.size()) +
                                " control positions, topology has " + std::to_string(control_vertex_count_));
  if (!impl_->stencils) {
    out.assign(control.begin(), control.end());
    return;
  }
  const Far::StencilTableReal<float>& st = *impl_->stencils;
  const int n = st.GetNumStencils();
  std::vector<Imath::V3f>& finest = impl_->finest;
  finest.resize(n);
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
    finest[s] = Imath::V3f(x, y, z);
  }
  out.resize(n);
  for (int i = 0; i < n; ++i) out[i] = impl_->limit.apply(i, finest);
}

void Subdivider::evaluate(std::span<const Imath::V3f> control, RefinedFrame& out) const {
  evaluate(control, out.positions);
  // Area-weighted normals first: they stand in where the limit tangents are degenerate.
  smooth_vertex_normals(refined_, out.positions, out.normals);
  if (!impl_->stencils) return;
  const std::vector<Imath::V3f>& finest = impl_->finest;
  for (int i = 0; i < refined_.vertex_count; ++i) {
    const Imath::V3f n = impl_->tangent_u.apply(i, finest).cross(impl_->tangent_v.apply(i, finest));
    const float len = n.length();
    if (len > 0.0f && std::isfinite(len)) out.normals[i] = n / len;
  }
}

std::vector<Imath::V3f> refine_positions_reference(const MeshTopology& control, int level,
                                                   std::span<const Imath::V3f> pos) {
  validate(control);
  if (static_cast<int>(pos.size()) != control.vertex_count)
    throw std::invalid_argument("refine_positions_reference: position count mismatch");
  if (level == 0) return {pos.begin(), pos.end()};
  auto refiner = make_refiner(control, polygons_of(control), level);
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
  std::vector<Vertex> limit(n);
  primvar.Limit(src, limit);
  std::vector<Imath::V3f> out(n);
  for (int i = 0; i < n; ++i) out[i] = limit[i].p;
  return out;
}

}  // namespace mien::render
