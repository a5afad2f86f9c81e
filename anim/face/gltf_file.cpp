#include "anim/face/character.h"

#include "base/input_error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <tuple>

#include <Imath/ImathMatrix.h>
#include <Imath/ImathQuat.h>

#include "anim/face/gltf_model.h"

// The character's mesh in glTF 2.0 (docs/character.md, "What the loader expects of the glTF").
namespace mien::anim {
namespace {

constexpr const char* kDeformableExtra = "mien_deformable";
// The modelled polygons of a primitive's triangles (Character::polygon_sizes), so quads survive
// the round trip through glTF's triangles and subdivide as Catmull-Clark.
constexpr const char* kPolygonSizesExtra = "mien_polygon_sizes";
// Which character vertex each glTF vertex is, where texture coordinates split a vertex at a UV
// seam (docs/character.md, "Texture coordinates and maps"): the first vertices are the
// character's own, in order; each later one names the vertex it is a copy of.
constexpr const char* kVertexAttribute = "_MIEN_VERTEX";
constexpr const char* kTextureTransform = "KHR_texture_transform";

Imath::M44d node_local(const tinygltf::Node& n) {
  Imath::M44d m;  // identity
  if (n.matrix.size() == 16) {
    // glTF is column-major with column vectors; Imath uses row vectors: same element order.
    double v[16];
    for (int i = 0; i < 16; ++i) v[i] = n.matrix[i];
    std::memcpy(&m[0][0], v, sizeof v);
    return m;
  }
  Imath::M44d s, r, t;
  if (n.scale.size() == 3) s.setScale(Imath::V3d(n.scale[0], n.scale[1], n.scale[2]));
  if (n.rotation.size() == 4)
    r = Imath::Quatd(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized().toMatrix44();
  if (n.translation.size() == 3) t.setTranslation(Imath::V3d(n.translation[0], n.translation[1], n.translation[2]));
  return s * r * t;
}

struct AccessorView {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
};

AccessorView view_accessor(const tinygltf::Model& m, int index, const std::string& file, const std::string& field,
                           int want_type, std::initializer_list<int> want_components) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size()))
    throw InputError(file, 0, field + ": accessor " + std::to_string(index) + " does not exist");
  const auto& a = m.accessors[index];
  const std::string where = field + " (accessors[" + std::to_string(index) + "])";
  if (a.sparse.isSparse) throw InputError(file, 0, where + ": sparse accessors are not supported");
  if (a.type != want_type) throw InputError(file, 0, where + ": wrong \"type\"");
  if (std::find(want_components.begin(), want_components.end(), a.componentType) == want_components.end())
    throw InputError(file, 0, where + ": unsupported \"componentType\" " + std::to_string(a.componentType));
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size()))
    throw InputError(file, 0, where + ": missing or invalid \"bufferView\"");
  const auto& bv = m.bufferViews[a.bufferView];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m.buffers.size()))
    throw InputError(file, 0, where + ": bufferView has an invalid \"buffer\"");
  const auto& buf = m.buffers[bv.buffer].data;
  const std::size_t elem = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(a.componentType)) *
                           static_cast<std::size_t>(tinygltf::GetNumComponentsInType(a.type));
  const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
  // Every size here comes from the file: compare without sums or products that could wrap, so
  // a huge "count" or offset cannot pass the check and read outside the buffer.
  const bool view_fits = bv.byteOffset <= buf.size() && bv.byteLength <= buf.size() - bv.byteOffset;
  const bool data_fits = a.count == 0 || (a.byteOffset <= bv.byteLength && elem <= bv.byteLength - a.byteOffset &&
                                          (a.count - 1) <= (bv.byteLength - a.byteOffset - elem) / stride);
  if (!view_fits || !data_fits) throw InputError(file, 0, where + ": data runs past its bufferView or buffer");
  const std::size_t begin = bv.byteOffset + a.byteOffset;
  return {buf.data() + begin, stride, a.count};
}

std::uint32_t read_index(const unsigned char* p, int component) {
  switch (component) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    default: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
  }
}

void default_color_hint(const std::string& m, std::array<double, 4>& rgba) {
  static const std::map<std::string, std::array<double, 4>> colors = {
      {"skin", {0.80, 0.58, 0.47, 1}}, {"sclera", {0.92, 0.90, 0.86, 1}}, {"iris", {0.28, 0.36, 0.22, 1}},
      {"pupil", {0.02, 0.02, 0.02, 1}}, {"teeth", {0.90, 0.87, 0.78, 1}}, {"mouth", {0.35, 0.08, 0.08, 1}}};
  const auto it = colors.find(m);
  rgba = it != colors.end() ? it->second : std::array<double, 4>{0.6, 0.6, 0.6, 1};
}

// A glTF vector of n numbers (KHR_texture_transform's offset and scale), or `fallback`.
Imath::V2f read_pair(const tinygltf::Value& object, const char* key, Imath::V2f fallback, const std::string& file,
                     const std::string& field) {
  if (!object.Has(key)) return fallback;
  const auto& v = object.Get(key);
  if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
    throw InputError(file, 0, field + "." + key + " must be two numbers");
  return {static_cast<float>(v.Get(0).GetNumberAsDouble()), static_cast<float>(v.Get(1).GetNumberAsDouble())};
}

// A material's texture as a file beside the glTF. An image embedded in the file (a buffer view
// or a data URI) or one read through another TEXCOORD set is not used: the material keeps its
// look's constants there (docs/character.md).
// `Info`: tinygltf's TextureInfo, NormalTextureInfo or OcclusionTextureInfo (the same fields).
template <class Info>
TextureRef read_texture(const tinygltf::Model& m, const Info& info, const std::filesystem::path& gltf,
                        const std::string& field) {
  TextureRef ref;
  const std::string file = gltf.string();
  if (info.index < 0) return ref;
  if (info.index >= static_cast<int>(m.textures.size()))
    throw InputError(file, 0, field + ".index: texture " + std::to_string(info.index) + " does not exist");
  const int source = m.textures[info.index].source;
  if (source < 0 || source >= static_cast<int>(m.images.size()))
    throw InputError(file, 0, "textures[" + std::to_string(info.index) + "].source: image " + std::to_string(source) + " does not exist");
  const std::string& uri = m.images[source].uri;
  if (info.texCoord != 0 || uri.empty() || uri.starts_with("data:")) return ref;
  ref.file = (gltf.parent_path() / uri).lexically_normal();
  if (!std::filesystem::is_regular_file(ref.file))
    throw InputError(file, 0, "images[" + std::to_string(source) + "].uri: " + ref.file.string() + " does not exist");
  if (const auto it = info.extensions.find(kTextureTransform); it != info.extensions.end()) {
    const std::string where = field + ".extensions." + kTextureTransform;
    ref.offset = read_pair(it->second, "offset", ref.offset, file, where);
    ref.scale = read_pair(it->second, "scale", ref.scale, file, where);
    if (it->second.Has("rotation")) {
      const auto& r = it->second.Get("rotation");
      if (!r.IsNumber()) throw InputError(file, 0, where + ".rotation must be a number");
      ref.rotation = static_cast<float>(r.GetNumberAsDouble());
    }
  }
  return ref;
}

// A material's pbrMetallicRoughness and emissive factors, each in [0, 1] as glTF requires.
MaterialFactors read_factors(const tinygltf::Model& m, int index, const std::string& file) {
  const tinygltf::Material& material = m.materials[index];
  const std::string where = "materials[" + std::to_string(index) + "]";
  const auto& pbr = material.pbrMetallicRoughness;
  const auto unit = [&](double v, const std::string& field) {
    if (!(v >= 0.0 && v <= 1.0)) throw InputError(file, 0, where + field + " must be in [0, 1]");
    return static_cast<float>(v);
  };
  if (pbr.baseColorFactor.size() != 4)
    throw InputError(file, 0, where + ".pbrMetallicRoughness.baseColorFactor must have 4 numbers");
  MaterialFactors f;
  for (int i = 0; i < 3; ++i) f.base_color[i] = unit(pbr.baseColorFactor[i], ".pbrMetallicRoughness.baseColorFactor");
  f.metallic = unit(pbr.metallicFactor, ".pbrMetallicRoughness.metallicFactor");
  f.roughness = unit(pbr.roughnessFactor, ".pbrMetallicRoughness.roughnessFactor");
  if (material.emissiveFactor.size() != 3) throw InputError(file, 0, where + ".emissiveFactor must have 3 numbers");
  for (int i = 0; i < 3; ++i) f.emissive[i] = unit(material.emissiveFactor[i], ".emissiveFactor");
  return f;
}

}  // namespace

void load_character_mesh(const std::filesystem::path& gltf, Character& c) {
  const std::string file = gltf.string();
  if (!std::filesystem::exists(gltf)) throw InputError(file, 0, "file does not exist");
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool binary = gltf.extension() == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, file)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, file);
  if (!ok) {
    std::string msg = err.empty() ? warn : err;
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw InputError(file, 0, "not a valid glTF 2.0 file: " + msg);
  }
  // Node order: depth-first from the default scene's root nodes; without scenes, from every
  // node that is no other node's child, so children still get their parents' transforms.
  std::vector<std::pair<int, Imath::M44d>> order;
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size()) ? model.defaultScene : 0;
    roots = model.scenes[s].nodes;
  } else {
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& node : model.nodes)
      for (int ch : node.children)
        if (ch >= 0 && ch < static_cast<int>(model.nodes.size())) is_child[ch] = true;
    for (int n = 0; n < static_cast<int>(model.nodes.size()); ++n)
      if (!is_child[n]) roots.push_back(n);
  }
  {
    std::vector<std::pair<int, Imath::M44d>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, Imath::M44d()});
    std::set<int> visited;
    while (!stack.empty()) {
      auto [n, parent] = stack.back();
      stack.pop_back();
      if (n < 0 || n >= static_cast<int>(model.nodes.size()) || !visited.insert(n).second)
        throw InputError(file, 0, "nodes: invalid or cyclic node index " + std::to_string(n));
      const Imath::M44d world = node_local(model.nodes[n]) * parent;
      order.push_back({n, world});
      const auto& ch = model.nodes[n].children;
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back({*it, world});
    }
  }
  std::map<std::string, int> material_index;
  std::map<int, int> uv_accessor_base;  // TEXCOORD_0 accessor -> its first entry of c.uvs
  std::vector<int> vertex_flag;  // -1 unknown, 0 false, 1 true
  bool any_polygons = false;     // a primitive gave mien_polygon_sizes
  for (const auto& [n, world] : order) {
    const int mi = model.nodes[n].mesh;
    if (mi < 0) continue;
    if (mi >= static_cast<int>(model.meshes.size()))
      throw InputError(file, 0, "nodes[" + std::to_string(n) + "].mesh: mesh " + std::to_string(mi) + " does not exist");
    std::map<int, int> accessor_base;  // POSITION accessor -> first merged vertex (within this node)
    const auto& mesh = model.meshes[mi];
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const auto& prim = mesh.primitives[pi];
      const std::string field = "meshes[" + std::to_string(mi) + "].primitives[" + std::to_string(pi) + "]";
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
        throw InputError(file, 0, field + ".mode is " + std::to_string(prim.mode) +
                                      "; only triangle primitives (mode 4) are supported");
      const auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) throw InputError(file, 0, field + ".attributes has no \"POSITION\"");
      auto [it, fresh] = accessor_base.try_emplace(pos_it->second, static_cast<int>(c.positions.size()));
      const AccessorView pv = view_accessor(model, pos_it->second, file, field + ".attributes.POSITION",
                                            TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT});
      // glTF vertex -> offset of its character vertex from the accessor's base (itself, unless
      // _MIEN_VERTEX says it is a UV seam's copy of an earlier one).
      std::vector<std::uint32_t> weld(pv.count);
      for (std::size_t v = 0; v < pv.count; ++v) weld[v] = static_cast<std::uint32_t>(v);
      std::size_t own_vertices = pv.count;
      if (const auto w = prim.attributes.find(kVertexAttribute); w != prim.attributes.end()) {
        const std::string where = field + ".attributes." + kVertexAttribute;
        const AccessorView wv = view_accessor(model, w->second, file, where, TINYGLTF_TYPE_SCALAR,
                                              {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        if (wv.count != pv.count) throw InputError(file, 0, where + " has a different count from POSITION");
        const int ct = model.accessors[w->second].componentType;
        for (std::size_t v = 0; v < pv.count; ++v) weld[v] = read_index(wv.data + v * wv.stride, ct);
        own_vertices = 0;
        while (own_vertices < pv.count && weld[own_vertices] == own_vertices) ++own_vertices;
        for (std::size_t v = own_vertices; v < pv.count; ++v)
          if (weld[v] >= own_vertices)
            throw InputError(file, 0, where + "[" + std::to_string(v) + "] = " + std::to_string(weld[v]) +
                                          " is not one of the first " + std::to_string(own_vertices) + " vertices");
      }
      if (fresh) {
        for (std::size_t v = 0; v < own_vertices; ++v) {
          float xyz[3];
          std::memcpy(xyz, pv.data + v * pv.stride, sizeof xyz);
          Imath::V3d p(xyz[0], xyz[1], xyz[2]);
          p = p * world;
          const Imath::V3f q(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
          if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
            throw InputError(file, 0, field + ".attributes.POSITION: vertex " + std::to_string(v) +
                                          " is not finite (after the node transforms)");
          c.positions.push_back(q);
          vertex_flag.push_back(-1);
        }
      }
      const int base = it->second;
      bool deformable = true;
      if (prim.extras.Has(kDeformableExtra)) {
        const auto& v = prim.extras.Get(kDeformableExtra);
        if (!v.IsBool()) throw InputError(file, 0, field + ".extras." + kDeformableExtra + " must be true or false");
        deformable = v.Get<bool>();
      }
      std::string mat_name = "default";
      if (prim.material >= 0) {
        if (prim.material >= static_cast<int>(model.materials.size()))
          throw InputError(file, 0, field + ".material: material " + std::to_string(prim.material) + " does not exist");
        mat_name = model.materials[prim.material].name;
        if (mat_name.empty()) mat_name = "material_" + std::to_string(prim.material);
      }
      auto [mit, mfresh] = material_index.try_emplace(mat_name, static_cast<int>(c.materials.size()));
      if (mfresh) {
        c.materials.push_back(mat_name);
        MaterialTextures textures;
        if (prim.material >= 0) {
          const auto& pbr = model.materials[prim.material].pbrMetallicRoughness;
          const std::string where = "materials[" + std::to_string(prim.material) + "].pbrMetallicRoughness.";
          textures.base_color = read_texture(model, pbr.baseColorTexture, gltf, where + "baseColorTexture");
          textures.metallic_roughness = read_texture(model, pbr.metallicRoughnessTexture, gltf, where + "metallicRoughnessTexture");
          const auto& material = model.materials[prim.material];
          const std::string at = "materials[" + std::to_string(prim.material) + "].";
          textures.normal = read_texture(model, material.normalTexture, gltf, at + "normalTexture");
          textures.normal_scale = static_cast<float>(material.normalTexture.scale);
          if (!std::isfinite(textures.normal_scale)) throw InputError(file, 0, at + "normalTexture.scale must be a finite number");
          textures.occlusion = read_texture(model, material.occlusionTexture, gltf, at + "occlusionTexture");
          textures.occlusion_strength = static_cast<float>(material.occlusionTexture.strength);
          if (!(textures.occlusion_strength >= 0.0f && textures.occlusion_strength <= 1.0f))
            throw InputError(file, 0, at + "occlusionTexture.strength must be in [0, 1]");
          textures.emissive = read_texture(model, material.emissiveTexture, gltf, at + "emissiveTexture");
          if (material.alphaMode == "MASK" || material.alphaMode == "BLEND") {
            if (!(material.alphaCutoff > 0.0 && material.alphaCutoff <= 1.0))
              throw InputError(file, 0, "materials[" + std::to_string(prim.material) + "].alphaCutoff must be in (0, 1]");
            textures.alpha_cutoff = static_cast<float>(material.alphaCutoff);
          }
        }
        c.material_textures.push_back(textures);
        c.material_factors.push_back(prim.material >= 0 ? read_factors(model, prim.material, file) : MaterialFactors{});
      }
      // The primitive's texture coordinates: one per glTF vertex, each accessor appended once.
      int uv_base = -1;
      if (const auto uv_it = prim.attributes.find("TEXCOORD_0"); uv_it != prim.attributes.end()) {
        const AccessorView uv = view_accessor(model, uv_it->second, file, field + ".attributes.TEXCOORD_0",
                                              TINYGLTF_TYPE_VEC2, {TINYGLTF_COMPONENT_TYPE_FLOAT});
        if (uv.count != pv.count) throw InputError(file, 0, field + ".attributes.TEXCOORD_0 has a different count from POSITION");
        auto [uv_it2, uv_fresh] = uv_accessor_base.try_emplace(uv_it->second, static_cast<int>(c.uvs.size()));
        if (uv_fresh)
          for (std::size_t v = 0; v < uv.count; ++v) {
            float st[2];
            std::memcpy(st, uv.data + v * uv.stride, sizeof st);
            if (!std::isfinite(st[0]) || !std::isfinite(st[1]))
              throw InputError(file, 0, field + ".attributes.TEXCOORD_0: coordinate " + std::to_string(v) + " is not finite");
            c.uvs.emplace_back(st[0], st[1]);
          }
        uv_base = uv_it2->second;
      }
      std::vector<std::uint32_t> idx;
      if (prim.indices >= 0) {
        const AccessorView iv = view_accessor(model, prim.indices, file, field + ".indices", TINYGLTF_TYPE_SCALAR,
                                              {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        const int ct = model.accessors[prim.indices].componentType;
        for (std::size_t k = 0; k < iv.count; ++k) idx.push_back(read_index(iv.data + k * iv.stride, ct));
      } else {
        for (std::size_t k = 0; k < pv.count; ++k) idx.push_back(static_cast<std::uint32_t>(k));
      }
      if (idx.size() % 3 != 0)
        throw InputError(file, 0, field + ".indices: " + std::to_string(idx.size()) + " indices is not a multiple of 3");
      for (std::size_t k = 0; k < idx.size(); k += 3) {
        std::array<int, 3> t{}, t_uv{-1, -1, -1};
        for (int j = 0; j < 3; ++j) {
          if (idx[k + j] >= pv.count)
            throw InputError(file, 0, field + ".indices[" + std::to_string(k + j) + "] = " + std::to_string(idx[k + j]) +
                                          " is out of range (POSITION has " + std::to_string(pv.count) + " vertices)");
          t[j] = base + static_cast<int>(weld[idx[k + j]]);
          if (uv_base >= 0) t_uv[j] = uv_base + static_cast<int>(idx[k + j]);
          int& f = vertex_flag[t[j]];
          f = (f == -1) ? (deformable ? 1 : 0) : (f && deformable ? 1 : 0);
        }
        c.triangles.push_back(t);
        c.triangle_uvs.push_back(t_uv);
        c.triangle_material.push_back(mit->second);
      }
      const std::size_t triangles = idx.size() / 3;
      if (prim.extras.Has(kPolygonSizesExtra)) {
        const auto& v = prim.extras.Get(kPolygonSizesExtra);
        const std::string extra = field + ".extras." + kPolygonSizesExtra;
        if (!v.IsArray()) throw InputError(file, 0, extra + " must be an array of polygon sizes");
        std::size_t covered = 0;
        const std::size_t first = c.triangles.size() - triangles;
        for (std::size_t k = 0; k < v.ArrayLen(); ++k) {
          const auto& n = v.Get(static_cast<int>(k));
          if (!n.IsInt() || n.Get<int>() < 3)
            throw InputError(file, 0, extra + "[" + std::to_string(k) + "] is not a polygon size (3 or more)");
          c.polygon_sizes.push_back(n.Get<int>());
          // The polygon's triangles must be its fan (v0 v1 v2), (v0 v2 v3), ...
          const std::size_t t0 = first + covered;
          for (std::size_t t = t0 + 1; t < t0 + n.Get<int>() - 2 && t < c.triangles.size(); ++t)
            if (c.triangles[t][0] != c.triangles[t0][0] || c.triangles[t][1] != c.triangles[t - 1][2])
              throw InputError(file, 0, extra + "[" + std::to_string(k) + "]: triangles " + std::to_string(t - 1 - first) +
                                            " and " + std::to_string(t - first) + " are not one polygon's fan");
          covered += static_cast<std::size_t>(n.Get<int>() - 2);
        }
        if (covered != triangles)
          throw InputError(file, 0, extra + " covers " + std::to_string(covered) + " triangles; the primitive has " +
                                        std::to_string(triangles));
        any_polygons = true;
      } else {
        c.polygon_sizes.insert(c.polygon_sizes.end(), triangles, 3);
      }
    }
  }
  if (!any_polygons) c.polygon_sizes.clear();
  // Texture coordinates where any primitive has them; a primitive without reads (0, 0).
  if (c.uvs.empty()) {
    c.triangle_uvs.clear();
  } else {
    const int origin = static_cast<int>(c.uvs.size());
    bool used_origin = false;
    for (auto& t : c.triangle_uvs)
      for (int& uv : t)
        if (uv < 0) uv = origin, used_origin = true;
    if (used_origin) c.uvs.emplace_back(0.0f, 0.0f);
  }
  const bool any_texture = std::any_of(c.material_textures.begin(), c.material_textures.end(),
                                       [](const MaterialTextures& t) { return t != MaterialTextures{}; });
  if (!any_texture) c.material_textures.clear();
  if (c.triangles.empty()) throw InputError(file, 0, "meshes: no triangles found in the scene");
  c.deformable.assign(vertex_flag.size(), true);
  for (std::size_t v = 0; v < vertex_flag.size(); ++v) c.deformable[v] = vertex_flag[v] != 0;
}

int append_buffer_view(tinygltf::Model& m, const void* data, std::size_t n, int target) {
  if (m.buffers.empty()) m.buffers.emplace_back();
  std::vector<unsigned char>& buffer = m.buffers[0].data;
  while (buffer.size() % 4) buffer.push_back(0);
  tinygltf::BufferView bv;
  bv.buffer = 0;
  bv.byteOffset = buffer.size();
  bv.byteLength = n;
  bv.target = target;
  const auto* b = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), b, b + n);
  m.bufferViews.push_back(bv);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

namespace {

// The glTF vertices of a character with texture coordinates: the character's own vertices
// first, each with the coordinate of the first corner that uses it, then a copy of a vertex for
// each other coordinate its corners give it (the far side of a UV seam).
struct SeamVertices {
  std::vector<int> vertex;                   // glTF vertex -> character vertex
  std::vector<Imath::V2f> uv;                // glTF vertex -> its coordinate
  std::vector<std::array<int, 3>> corners;   // per triangle, its corners' glTF vertices
};

SeamVertices seam_vertices(const Character& c) {
  const std::size_t n = c.positions.size();
  SeamVertices out;
  out.vertex.resize(n);
  for (std::size_t v = 0; v < n; ++v) out.vertex[v] = static_cast<int>(v);
  out.uv.assign(n, Imath::V2f(0.0f));
  std::vector<bool> seen(n, false);
  std::map<std::tuple<int, float, float>, int> copies;
  out.corners.resize(c.triangles.size());
  for (std::size_t t = 0; t < c.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = c.triangles[t][k];
      const Imath::V2f uv = c.uvs[c.triangle_uvs[t][k]];
      int& slot = out.corners[t][k];
      if (!seen[v]) {
        seen[v] = true;
        out.uv[v] = uv;
        slot = v;
      } else if (out.uv[v] == uv) {
        slot = v;
      } else {
        auto [it, fresh] = copies.try_emplace({v, uv.x, uv.y}, static_cast<int>(out.vertex.size()));
        if (fresh) {
          out.vertex.push_back(v);
          out.uv.push_back(uv);
        }
        slot = it->second;
      }
    }
  return out;
}

template <class T>
int add_accessor(tinygltf::Model& m, const std::vector<T>& values, std::size_t count, int component, int type, int target) {
  tinygltf::Accessor a;
  a.bufferView = append_buffer_view(m, values.data(), values.size() * sizeof(T), target);
  a.componentType = component;
  a.type = type;
  a.count = count;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

}  // namespace

std::vector<int> gltf_vertex_sources(const Character& c) {
  if (!c.triangle_uvs.empty()) return seam_vertices(c).vertex;
  std::vector<int> own(c.positions.size());
  for (std::size_t v = 0; v < own.size(); ++v) own[v] = static_cast<int>(v);
  return own;
}

tinygltf::Model character_gltf_model(const Character& c, bool with_texture_coordinates) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "mien save_character";
  m.buffers.emplace_back();
  m.buffers[0].name = "character";
  const bool uvs = with_texture_coordinates && !c.triangle_uvs.empty();
  const SeamVertices seams = uvs ? seam_vertices(c) : SeamVertices{};
  // One POSITION accessor shared by every primitive keeps the merged vertex order exactly.
  std::vector<float> pos;
  Imath::V3f lo(1e30f), hi(-1e30f);
  for (const auto& p : c.positions) {
    pos.insert(pos.end(), {p.x, p.y, p.z});
    for (int k = 0; k < 3; ++k) { lo[k] = std::min(lo[k], p[k]); hi[k] = std::max(hi[k], p[k]); }
  }
  for (std::size_t s = c.positions.size(); s < seams.vertex.size(); ++s) {
    const Imath::V3f& p = c.positions[seams.vertex[s]];
    pos.insert(pos.end(), {p.x, p.y, p.z});
  }
  {
    tinygltf::Accessor a;
    a.bufferView = append_buffer_view(m, pos.data(), pos.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = pos.size() / 3;
    a.minValues = {lo.x, lo.y, lo.z};
    a.maxValues = {hi.x, hi.y, hi.z};
    m.accessors.push_back(a);
  }
  int uv_accessor = -1, vertex_accessor = -1;
  if (uvs) {
    std::vector<float> st;
    for (const Imath::V2f& uv : seams.uv) st.insert(st.end(), {uv.x, uv.y});
    uv_accessor = add_accessor(m, st, seams.uv.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2,
                               TINYGLTF_TARGET_ARRAY_BUFFER);
    std::vector<std::uint32_t> vertex(seams.vertex.begin(), seams.vertex.end());
    vertex_accessor = add_accessor(m, vertex, vertex.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                   TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  for (const auto& name : c.materials) {
    tinygltf::Material mat;
    mat.name = name;
    std::array<double, 4> rgba{};
    default_color_hint(name, rgba);
    mat.pbrMetallicRoughness.baseColorFactor = {rgba[0], rgba[1], rgba[2], rgba[3]};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = name == "sclera" || name == "iris" || name == "pupil" ? 0.2 : 0.6;
    m.materials.push_back(mat);
  }
  // A character loaded from a glTF keeps its own factors (a user's materials the look does not name).
  for (std::size_t i = 0; i < c.material_factors.size() && i < m.materials.size(); ++i) {
    const MaterialFactors& f = c.material_factors[i];
    auto& pbr = m.materials[i].pbrMetallicRoughness;
    pbr.baseColorFactor = {f.base_color.x, f.base_color.y, f.base_color.z, 1.0};
    pbr.metallicFactor = f.metallic;
    pbr.roughnessFactor = f.roughness;
    m.materials[i].emissiveFactor = {f.emissive.x, f.emissive.y, f.emissive.z};
  }
  tinygltf::Mesh mesh;
  mesh.name = "character";
  // One primitive per run of triangles with the same material and flag, in triangle order. A
  // polygon's triangles share both, so no polygon straddles two primitives.
  std::vector<int> polygon_at(c.polygon_sizes.empty() ? 0 : c.triangles.size() + 1, -1);  // first triangle -> polygon
  for (std::size_t p = 0, t = 0; p < c.polygon_sizes.size(); t += c.polygon_sizes[p] - 2, ++p)
    if (t < polygon_at.size()) polygon_at[t] = static_cast<int>(p);
  std::size_t t0 = 0;
  while (t0 < c.triangles.size()) {
    std::size_t t1 = t0;
    const int mat = c.triangle_material[t0];
    const bool def = c.deformable[c.triangles[t0][0]];
    while (t1 < c.triangles.size() && c.triangle_material[t1] == mat && c.deformable[c.triangles[t1][0]] == def) ++t1;
    std::vector<std::uint32_t> idx;
    for (std::size_t t = t0; t < t1; ++t)
      for (int v : uvs ? seams.corners[t] : c.triangles[t]) idx.push_back(static_cast<std::uint32_t>(v));
    tinygltf::Accessor a;
    a.bufferView = append_buffer_view(m, idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = idx.size();
    m.accessors.push_back(a);
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = 0;
    if (uvs) {
      prim.attributes["TEXCOORD_0"] = uv_accessor;
      prim.attributes[kVertexAttribute] = vertex_accessor;
    }
    prim.indices = static_cast<int>(m.accessors.size()) - 1;
    prim.material = mat;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Value::Object extras;
    extras[kDeformableExtra] = tinygltf::Value(def);
    if (!polygon_at.empty()) {
      tinygltf::Value::Array sizes;
      for (std::size_t t = t0; t < t1; ++t)
        if (polygon_at[t] >= 0) sizes.emplace_back(c.polygon_sizes[polygon_at[t]]);
      extras[kPolygonSizesExtra] = tinygltf::Value(sizes);
    }
    prim.extras = tinygltf::Value(extras);
    mesh.primitives.push_back(prim);
    t0 = t1;
  }
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = "character";
  node.mesh = 0;
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

namespace {

// The materials' textures as images beside the glTF (URIs relative to it).
void add_material_textures(tinygltf::Model& m, const Character& c, const std::filesystem::path& gltf) {
  const auto add = [&](const TextureRef& ref, tinygltf::TextureInfo& info) {
    if (ref.file.empty()) return;
    tinygltf::Image image;
    image.uri = std::filesystem::path(ref.file).lexically_proximate(gltf.parent_path().empty() ? "." : gltf.parent_path()).generic_string();
    m.images.push_back(image);
    tinygltf::Texture texture;
    texture.source = static_cast<int>(m.images.size()) - 1;
    m.textures.push_back(texture);
    info.index = static_cast<int>(m.textures.size()) - 1;
    if (ref.offset != Imath::V2f(0.0f) || ref.scale != Imath::V2f(1.0f) || ref.rotation != 0.0f) {
      tinygltf::Value::Object transform;
      transform["offset"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(ref.offset.x), tinygltf::Value(ref.offset.y)});
      transform["scale"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(ref.scale.x), tinygltf::Value(ref.scale.y)});
      transform["rotation"] = tinygltf::Value(ref.rotation);
      info.extensions[kTextureTransform] = tinygltf::Value(transform);
      if (std::find(m.extensionsUsed.begin(), m.extensionsUsed.end(), kTextureTransform) == m.extensionsUsed.end())
        m.extensionsUsed.push_back(kTextureTransform);
    }
  };
  for (std::size_t i = 0; i < c.material_textures.size(); ++i) {
    auto& pbr = m.materials[i].pbrMetallicRoughness;
    add(c.material_textures[i].base_color, pbr.baseColorTexture);
    add(c.material_textures[i].metallic_roughness, pbr.metallicRoughnessTexture);
    tinygltf::Material& material = m.materials[i];
    tinygltf::TextureInfo normal, occlusion;
    add(c.material_textures[i].normal, normal);
    material.normalTexture.index = normal.index;
    material.normalTexture.extensions = normal.extensions;
    material.normalTexture.scale = c.material_textures[i].normal_scale;
    add(c.material_textures[i].occlusion, occlusion);
    material.occlusionTexture.index = occlusion.index;
    material.occlusionTexture.extensions = occlusion.extensions;
    material.occlusionTexture.strength = c.material_textures[i].occlusion_strength;
    add(c.material_textures[i].emissive, material.emissiveTexture);
    // The factors multiply the textures (glTF): white and 1 leave them as they are, where the
    // character has no factors of its own (a builder's, whose maps replace the look's constants).
    if (c.material_factors.empty() && !c.material_textures[i].base_color.file.empty())
      pbr.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
    if (c.material_factors.empty() && !c.material_textures[i].metallic_roughness.file.empty()) pbr.roughnessFactor = 1.0;
    if (c.material_textures[i].alpha_cutoff > 0.0f) {
      m.materials[i].alphaMode = "MASK";
      m.materials[i].alphaCutoff = c.material_textures[i].alpha_cutoff;
      m.materials[i].doubleSided = true;  // a card is seen from both sides
    }
  }
}

}  // namespace

void save_character_mesh(const Character& c, const std::filesystem::path& gltf) {
  tinygltf::Model m = character_gltf_model(c, true);
  add_material_textures(m, c, gltf);
  if (!gltf.parent_path().empty()) std::filesystem::create_directories(gltf.parent_path());
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&m, gltf.string(), true, true, true, gltf.extension() == ".glb"))
    throw std::runtime_error("save_character: cannot write " + gltf.string());
}

}  // namespace mien::anim
