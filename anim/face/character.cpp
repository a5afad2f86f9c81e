#include "anim/face/character.h"

#include "anim/base/atomic_file.h"
#include "anim/base/read_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Imath/ImathMatrix.h>
#include <Imath/ImathQuat.h>
#include <nlohmann/json.hpp>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include "anim/base/input_error.h"
#include "anim/face/embedding.h"

namespace mien::anim {
namespace {

using json = nlohmann::json;

constexpr const char* kDeformableExtra = "mien_deformable";

// Line of the n-th (0-based) occurrence of "key" used as an object key, 0 when not found.
int line_of_key(const std::string& text, const std::string& key, int nth = 0) {
  const std::string needle = "\"" + key + "\"";
  std::size_t pos = 0;
  int seen = 0;
  while ((pos = text.find(needle, pos)) != std::string::npos) {
    std::size_t q = pos + needle.size();
    while (q < text.size() && std::isspace(static_cast<unsigned char>(text[q]))) ++q;
    if (q < text.size() && text[q] == ':') {
      if (seen++ == nth) return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
    }
    pos += needle.size();
  }
  return 0;
}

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

void load_mesh(const std::filesystem::path& gltf, Character& c) {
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
  std::vector<int> vertex_flag;  // -1 unknown, 0 false, 1 true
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
      if (fresh) {
        for (std::size_t v = 0; v < pv.count; ++v) {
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
      if (mfresh) c.materials.push_back(mat_name);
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
        std::array<int, 3> t{};
        for (int j = 0; j < 3; ++j) {
          if (idx[k + j] >= pv.count)
            throw InputError(file, 0, field + ".indices[" + std::to_string(k + j) + "] = " + std::to_string(idx[k + j]) +
                                          " is out of range (POSITION has " + std::to_string(pv.count) + " vertices)");
          t[j] = base + static_cast<int>(idx[k + j]);
          int& f = vertex_flag[t[j]];
          f = (f == -1) ? (deformable ? 1 : 0) : (f && deformable ? 1 : 0);
        }
        c.triangles.push_back(t);
        c.triangle_material.push_back(mit->second);
      }
    }
  }
  if (c.triangles.empty()) throw InputError(file, 0, "meshes: no triangles found in the scene");
  c.deformable.assign(vertex_flag.size(), true);
  for (std::size_t v = 0; v < vertex_flag.size(); ++v) c.deformable[v] = vertex_flag[v] != 0;
}

// Rejects duplicate keys while parsing.
json parse_json_strict(const std::string& text, const std::string& file) {
  std::vector<std::set<std::string>> keys;
  std::map<std::string, int> key_count;
  auto cb = [&](int, json::parse_event_t ev, json& parsed) {
    if (ev == json::parse_event_t::object_start) keys.emplace_back();
    else if (ev == json::parse_event_t::object_end) { if (!keys.empty()) keys.pop_back(); }
    else if (ev == json::parse_event_t::key) {
      const std::string k = parsed.get<std::string>();
      const int nth = key_count[k]++;
      if (!keys.empty() && !keys.back().insert(k).second)
        throw InputError(file, line_of_key(text, k, nth), "duplicate field \"" + k + "\"");
    }
    return true;
  };
  try {
    return json::parse(text, cb);
  } catch (const json::parse_error& e) {
    const std::size_t byte = std::min<std::size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
    throw InputError(file, line, std::string("malformed JSON: ") + e.what());
  }
}

void load_keypoints(const std::filesystem::path& path, Character& c) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw InputError(file, 0, "file does not exist");
  const std::string text = read_file(path);
  const json j = parse_json_strict(text, file);
  if (!j.is_object()) throw InputError(file, 1, "the top level must be a JSON object");
  if (j.contains("format") && j["format"] != "mien-keypoints")
    throw InputError(file, line_of_key(text, "format"), "\"format\" must be \"mien-keypoints\"");
  if (j.contains("version") && j["version"] != 1)
    throw InputError(file, line_of_key(text, "version"), "\"version\" must be 1");
  if (j.contains("source")) {
    if (!j["source"].is_string()) throw InputError(file, line_of_key(text, "source"), "\"source\" must be a string");
    c.source = j["source"].get<std::string>();
  }
  if (!j.contains("keypoints") || !j["keypoints"].is_object())
    throw InputError(file, line_of_key(text, "keypoints"), "\"keypoints\" must be an object of name: vertex index");
  const int n = static_cast<int>(c.positions.size());
  for (const auto& [name, v] : j["keypoints"].items()) {
    const int line = line_of_key(text, name);
    if (!v.is_number_integer())
      throw InputError(file, line, "keypoints.\"" + name + "\" must be an integer vertex index");
    const auto idx = v.get<long long>();
    if (idx < 0 || idx >= n)
      throw InputError(file, line, "keypoints.\"" + name + "\" = " + std::to_string(idx) +
                                       " is out of range (the mesh has " + std::to_string(n) + " vertices)");
    c.keypoints[name] = static_cast<int>(idx);
  }
  if (!j.contains("regions") || !j["regions"].is_array())
    throw InputError(file, line_of_key(text, "regions"), "\"regions\" must be an array of {name, keypoints, auxiliary}");
  for (std::size_t ri = 0; ri < j["regions"].size(); ++ri) {
    const auto& r = j["regions"][ri];
    const std::string where = "regions[" + std::to_string(ri) + "]";
    const int rline = line_of_key(text, "name", static_cast<int>(ri));
    if (!r.is_object() || !r.contains("name") || !r["name"].is_string())
      throw InputError(file, rline, where + ".name must be a string");
    Character::Region reg;
    reg.name = r["name"].get<std::string>();
    if (!r.contains("keypoints") || !r["keypoints"].is_array())
      throw InputError(file, rline, where + ".keypoints must be an array of keypoint names");
    for (const auto& k : r["keypoints"]) {
      if (!k.is_string()) throw InputError(file, rline, where + ".keypoints: entries must be strings");
      reg.keypoints.push_back(k.get<std::string>());
    }
    if (!r.contains("auxiliary") || !r["auxiliary"].is_array())
      throw InputError(file, rline, where + ".auxiliary must be an array of vertex indices");
    for (const auto& a : r["auxiliary"]) {
      if (!a.is_number_integer()) throw InputError(file, rline, where + ".auxiliary: entries must be integers");
      const auto idx = a.get<long long>();
      if (idx < 0 || idx >= n)
        throw InputError(file, rline, where + ".auxiliary: vertex " + std::to_string(idx) + " is out of range (the mesh has " +
                                          std::to_string(n) + " vertices)");
      reg.auxiliary.push_back(static_cast<int>(idx));
    }
    c.regions.push_back(std::move(reg));
  }
  if (j.contains("dffd_plane")) {
    const int line = line_of_key(text, "dffd_plane");
    if (j["dffd_plane"] == "frontal") c.dffd_plane = DffdPlane::frontal;
    else if (j["dffd_plane"] == "cylinder") c.dffd_plane = DffdPlane::cylinder;
    else throw InputError(file, line, "\"dffd_plane\" must be \"frontal\" or \"cylinder\"");
  }
  if (j.contains("vertex_sets")) {
    const int line = line_of_key(text, "vertex_sets");
    if (!j["vertex_sets"].is_object()) throw InputError(file, line, "\"vertex_sets\" must be an object of name: [vertex indices]");
    for (const auto& [name, list] : j["vertex_sets"].items()) {
      const int nline = line_of_key(text, name);
      if (std::find(kVertexSetNames.begin(), kVertexSetNames.end(), name) == kVertexSetNames.end())
        throw InputError(file, nline, "vertex_sets.\"" + name + "\" is not a known set (jaw, eyeball_l/_r, lid_upper_l/_r, lid_lower_l/_r)");
      if (!list.is_array()) throw InputError(file, nline, "vertex_sets.\"" + name + "\" must be an array of vertex indices");
      std::vector<int>& set = c.vertex_sets[name];
      for (const auto& v : list) {
        if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() >= n)
          throw InputError(file, nline, "vertex_sets.\"" + name + "\": entries must be vertex indices below " + std::to_string(n));
        set.push_back(v.get<int>());
      }
    }
  }
  if (j.contains("follows")) {
    const int line = line_of_key(text, "follows");
    if (!j["follows"].is_array()) throw InputError(file, line, "\"follows\" must be an array of {keypoint, follows}");
    for (const auto& f : j["follows"]) {
      if (!f.is_object() || !f.contains("keypoint") || !f["keypoint"].is_string() || !f.contains("follows") ||
          !f["follows"].is_array() || f["follows"].empty())
        throw InputError(file, line, "follows: each entry must be {\"keypoint\": name, \"follows\": [names]}");
      std::vector<std::string> leaders;
      for (const auto& l : f["follows"]) {
        if (!l.is_string()) throw InputError(file, line, "follows: leader names must be strings");
        leaders.push_back(l.get<std::string>());
      }
      c.follows.emplace_back(f["keypoint"].get<std::string>(), std::move(leaders));
    }
  }
  if (j.contains("pivots")) {
    const int line = line_of_key(text, "pivots");
    if (!j["pivots"].is_object()) throw InputError(file, line, "\"pivots\" must be an object of name: [x, y, z]");
    for (const auto& [name, p] : j["pivots"].items()) {
      const int nline = line_of_key(text, name);
      if (std::find(kPivotNames.begin(), kPivotNames.end(), name) == kPivotNames.end())
        throw InputError(file, nline, "pivots.\"" + name + "\" is not a known pivot (jaw, eye_l, eye_r)");
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number() ||
          !std::isfinite(p[0].get<double>()) || !std::isfinite(p[1].get<double>()) || !std::isfinite(p[2].get<double>()))
        throw InputError(file, nline, "pivots.\"" + name + "\" must be three finite numbers [x, y, z] in metres");
      c.pivots[name] = Imath::V3f(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
    }
  }
  validate_character(c, file);
}

void default_color_hint(const std::string& m, std::array<double, 4>& rgba) {
  static const std::map<std::string, std::array<double, 4>> colors = {
      {"skin", {0.80, 0.58, 0.47, 1}}, {"sclera", {0.92, 0.90, 0.86, 1}}, {"iris", {0.28, 0.36, 0.22, 1}},
      {"pupil", {0.02, 0.02, 0.02, 1}}, {"teeth", {0.90, 0.87, 0.78, 1}}, {"mouth", {0.35, 0.08, 0.08, 1}}};
  const auto it = colors.find(m);
  rgba = it != colors.end() ? it->second : std::array<double, 4>{0.6, 0.6, 0.6, 1};
}

float cross2(const Imath::V2f& o, const Imath::V2f& a, const Imath::V2f& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

}  // namespace

const Character::Region* Character::region(std::string_view name) const {
  for (const auto& r : regions)
    if (r.name == name) return &r;
  return nullptr;
}

int Character::keypoint(std::string_view name) const {
  const auto it = keypoints.find(std::string(name));
  if (it == keypoints.end()) throw std::out_of_range("no keypoint " + std::string(name));
  return it->second;
}

const std::vector<std::string>& required_keypoint_names() {
  static const std::vector<std::string> names = {
      "lip_upper_top", "lip_upper_low", "lip_upper_top_l", "lip_upper_top_r", "lip_upper_low_l", "lip_upper_low_r",
      "lip_lower_top", "lip_lower_bottom", "lip_lower_top_l", "lip_lower_top_r", "lip_lower_bottom_l",
      "lip_lower_bottom_r", "mouth_corner_l", "mouth_corner_r", "chin",
      "eyelid_upper_l", "eyelid_upper_r", "eyelid_upper_l_in", "eyelid_upper_l_out", "eyelid_upper_r_in",
      "eyelid_upper_r_out", "eyelid_lower_l", "eyelid_lower_r", "eyelid_lower_l_in", "eyelid_lower_l_out",
      "eyelid_lower_r_in", "eyelid_lower_r_out", "eye_corner_l_in", "eye_corner_l_out", "eye_corner_r_in",
      "eye_corner_r_out",
      "brow_l_inner", "brow_l_mid", "brow_l_outer", "brow_r_inner", "brow_r_mid", "brow_r_outer"};
  return names;
}

std::vector<Imath::V2f> convex_hull_xy(std::vector<Imath::V2f> p) {
  std::sort(p.begin(), p.end(), [](const Imath::V2f& a, const Imath::V2f& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Imath::V2f> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

float hull_inside_distance(const std::vector<Imath::V2f>& hull, const Imath::V2f& p) {
  if (hull.size() < 3) return -1e30f;
  float d = 1e30f;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Imath::V2f a = hull[i], b = hull[(i + 1) % hull.size()];
    const Imath::V2f e = b - a;
    const float len = e.length();
    if (len <= 0) continue;
    d = std::min(d, cross2(a, b, p) / len);  // CCW hull: left of every edge is inside
  }
  return d;
}

std::vector<Imath::V2f> region_hull(const Character& c, const Character::Region& r) {
  const FacePlane plane(c);
  std::vector<Imath::V2f> pts;
  for (int a : r.auxiliary) {
    const Imath::V2d q = plane.at(c, a);
    pts.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  }
  return convex_hull_xy(std::move(pts));
}

void validate_character(const Character& c, const std::string& file) {
  const int n = static_cast<int>(c.positions.size());
  if (c.deformable.size() != c.positions.size())
    throw InputError(file, 0, "deformable flags do not match the vertex count");
  if (c.triangle_material.size() != c.triangles.size())
    throw InputError(file, 0, "triangle materials do not match the triangle count");
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    for (int v : c.triangles[t])
      if (v < 0 || v >= n) throw InputError(file, 0, "triangle " + std::to_string(t) + " has an out-of-range vertex");
    if (c.triangle_material[t] < 0 || c.triangle_material[t] >= static_cast<int>(c.materials.size()))
      throw InputError(file, 0, "triangle " + std::to_string(t) + " has an out-of-range material");
  }
  std::map<int, std::string> by_vertex;
  for (const auto& [name, v] : c.keypoints) {
    if (v < 0 || v >= n) throw InputError(file, 0, "keypoints.\"" + name + "\" is out of range");
    if (!c.deformable[v])
      throw InputError(file, 0, "keypoints.\"" + name + "\" = " + std::to_string(v) + " is not a deformable (skin) vertex");
    auto [it, fresh] = by_vertex.try_emplace(v, name);
    if (!fresh)
      throw InputError(file, 0, "keypoints.\"" + name + "\" and keypoints.\"" + it->second +
                                    "\" are both bound to vertex " + std::to_string(v) + " (duplicate)");
  }
  for (const auto& name : required_keypoint_names())
    if (!c.keypoints.count(name)) throw InputError(file, 0, "keypoints: missing required keypoint \"" + name + "\"");
  std::set<std::string> region_names;
  for (const auto& r : c.regions) {
    const std::string where = "regions \"" + r.name + "\"";
    if (!region_names.insert(r.name).second) throw InputError(file, 0, where + ": duplicate region name");
    if (r.keypoints.empty()) throw InputError(file, 0, where + ".keypoints is empty");
    std::set<std::string> kset;
    for (const auto& k : r.keypoints) {
      if (!c.keypoints.count(k)) throw InputError(file, 0, where + ".keypoints names unknown keypoint \"" + k + "\"");
      if (!kset.insert(k).second) throw InputError(file, 0, where + ".keypoints lists \"" + k + "\" twice (duplicate)");
    }
    std::set<int> aset;
    for (int a : r.auxiliary) {
      if (a < 0 || a >= n) throw InputError(file, 0, where + ".auxiliary: vertex " + std::to_string(a) + " out of range");
      if (!aset.insert(a).second) throw InputError(file, 0, where + ".auxiliary lists vertex " + std::to_string(a) + " twice (duplicate)");
      if (by_vertex.count(a))
        throw InputError(file, 0, where + ".auxiliary: vertex " + std::to_string(a) + " is keypoint \"" + by_vertex[a] + "\"");
    }
    const auto hull = region_hull(c, r);
    if (hull.size() < 3) throw InputError(file, 0, where + ".auxiliary needs at least 3 non-collinear vertices");
    const FacePlane plane(c);
    for (const auto& k : r.keypoints) {
      const Imath::V2d p = plane.at(c, c.keypoints.at(k));
      if (hull_inside_distance(hull, Imath::V2f(static_cast<float>(p.x), static_cast<float>(p.y))) <= 0)
        throw InputError(file, 0, where + ": keypoint \"" + k + "\" is not inside the convex hull of the auxiliary vertices (in the DFFD plane)");
    }
  }
  for (const auto& [follower, leaders] : c.follows) {
    if (!c.keypoints.count(follower)) throw InputError(file, 0, "follows: \"" + follower + "\" is not a keypoint");
    for (const auto& l : leaders)
      if (!c.keypoints.count(l)) throw InputError(file, 0, "follows: \"" + follower + "\" follows unknown keypoint \"" + l + "\"");
  }
  for (auto req : kRequiredRegions)
    if (!region_names.count(std::string(req)))
      throw InputError(file, 0, "regions: missing required region \"" + std::string(req) + "\"");
}

Character load_character(const std::filesystem::path& gltf, const std::filesystem::path& keypoints) {
  Character c;
  load_mesh(gltf, c);
  c.source = gltf.string();
  load_keypoints(keypoints, c);
  return c;
}

void save_character(const Character& c, const std::filesystem::path& gltf, const std::filesystem::path& keypoints) {
  try {
    validate_character(c, "save_character");
  } catch (const InputError& e) {
    throw std::invalid_argument(e.what());
  }
  // Which vertices each flag covers must be representable: a primitive carries one flag, so a
  // triangle may not mix deformable and fixed vertices.
  for (const auto& t : c.triangles)
    if (c.deformable[t[0]] != c.deformable[t[1]] || c.deformable[t[0]] != c.deformable[t[2]])
      throw std::invalid_argument("save_character: a triangle mixes deformable and fixed vertices");
  std::vector<bool> used(c.positions.size(), false);
  for (const auto& t : c.triangles) for (int v : t) used[v] = true;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (!used[v] && !c.deformable[v])
      throw std::invalid_argument("save_character: fixed vertex " + std::to_string(v) + " is used by no triangle");

  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "mien save_character";
  tinygltf::Buffer buffer;
  auto append = [&](const void* p, std::size_t n) {
    while (buffer.data.size() % 4) buffer.data.push_back(0);
    const std::size_t off = buffer.data.size();
    const auto* b = static_cast<const unsigned char*>(p);
    buffer.data.insert(buffer.data.end(), b, b + n);
    return off;
  };
  // One POSITION accessor shared by every primitive keeps the merged vertex order exactly.
  std::vector<float> pos;
  Imath::V3f lo(1e30f), hi(-1e30f);
  for (const auto& p : c.positions) {
    pos.insert(pos.end(), {p.x, p.y, p.z});
    for (int k = 0; k < 3; ++k) { lo[k] = std::min(lo[k], p[k]); hi[k] = std::max(hi[k], p[k]); }
  }
  {
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = append(pos.data(), pos.size() * sizeof(float));
    bv.byteLength = pos.size() * sizeof(float);
    bv.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    m.bufferViews.push_back(bv);
    tinygltf::Accessor a;
    a.bufferView = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = c.positions.size();
    a.minValues = {lo.x, lo.y, lo.z};
    a.maxValues = {hi.x, hi.y, hi.z};
    m.accessors.push_back(a);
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
  tinygltf::Mesh mesh;
  mesh.name = "character";
  // One primitive per run of triangles with the same material and flag, in triangle order.
  std::size_t t0 = 0;
  while (t0 < c.triangles.size()) {
    std::size_t t1 = t0;
    const int mat = c.triangle_material[t0];
    const bool def = c.deformable[c.triangles[t0][0]];
    while (t1 < c.triangles.size() && c.triangle_material[t1] == mat && c.deformable[c.triangles[t1][0]] == def) ++t1;
    std::vector<std::uint32_t> idx;
    for (std::size_t t = t0; t < t1; ++t) for (int v : c.triangles[t]) idx.push_back(static_cast<std::uint32_t>(v));
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = append(idx.data(), idx.size() * 4);
    bv.byteLength = idx.size() * 4;
    bv.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    m.bufferViews.push_back(bv);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = idx.size();
    m.accessors.push_back(a);
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = 0;
    prim.indices = static_cast<int>(m.accessors.size()) - 1;
    prim.material = mat;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Value::Object extras;
    extras[kDeformableExtra] = tinygltf::Value(def);
    prim.extras = tinygltf::Value(extras);
    mesh.primitives.push_back(prim);
    t0 = t1;
  }
  m.meshes.push_back(mesh);
  buffer.name = "character";
  m.buffers.push_back(buffer);
  tinygltf::Node node;
  node.name = "character";
  node.mesh = 0;
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  if (!gltf.parent_path().empty()) std::filesystem::create_directories(gltf.parent_path());
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&m, gltf.string(), true, true, true, gltf.extension() == ".glb"))
    throw std::runtime_error("save_character: cannot write " + gltf.string());

  json j;
  j["format"] = "mien-keypoints";
  j["version"] = 1;
  std::error_code ec;
  auto rel = std::filesystem::relative(gltf, keypoints.parent_path().empty() ? "." : keypoints.parent_path(), ec);
  j["mesh"] = ec || rel.empty() ? gltf.filename().string() : rel.generic_string();
  j["source"] = c.source;
  j["units"] = "metres";
  j["keypoints"] = json::object();
  for (const auto& [name, v] : c.keypoints) j["keypoints"][name] = v;
  j["regions"] = json::array();
  for (const auto& r : c.regions) j["regions"].push_back({{"name", r.name}, {"keypoints", r.keypoints}, {"auxiliary", r.auxiliary}});
  if (c.dffd_plane != DffdPlane::frontal) j["dffd_plane"] = "cylinder";
  for (const auto& [name, set] : c.vertex_sets) j["vertex_sets"][name] = set;
  for (const auto& [name, p] : c.pivots) j["pivots"][name] = {p.x, p.y, p.z};
  for (const auto& [follower, leaders] : c.follows) j["follows"].push_back({{"keypoint", follower}, {"follows", leaders}});
  if (!keypoints.parent_path().empty()) std::filesystem::create_directories(keypoints.parent_path());
  write_file_atomically(keypoints, [&](std::ofstream& out) { out << j.dump(2) << "\n"; });
}

KeypointPositions keypoint_positions(const Character& c) {
  KeypointPositions positions;
  for (const auto& [name, vertex] : c.keypoints) positions.emplace(name, c.positions.at(vertex));
  return positions;
}

NeutralMeasures neutral_measures(const Character& c) { return neutral_measures(keypoint_positions(c)); }

NeutralMeasures neutral_measures(const KeypointPositions& keypoint_positions) {
  auto P = [&](const char* n) {
    const auto it = keypoint_positions.find(n);
    if (it == keypoint_positions.end()) throw std::out_of_range(std::string("keypoint '") + n + "' is missing");
    return it->second;
  };
  auto xy = [](const Imath::V3f& a, const Imath::V3f& b) { return std::hypot(a.x - b.x, a.y - b.y); };
  NeutralMeasures m;
  m.H = std::abs(P("lip_upper_top").y - P("chin").y);
  m.eye_opening_l = std::abs(P("eyelid_upper_l").y - P("eyelid_lower_l").y);
  m.eye_opening_r = std::abs(P("eyelid_upper_r").y - P("eyelid_lower_r").y);
  m.brow_width_l = xy(P("brow_l_inner"), P("brow_l_outer"));
  m.brow_width_r = xy(P("brow_r_inner"), P("brow_r_outer"));
  m.mouth_width = xy(P("mouth_corner_l"), P("mouth_corner_r"));
  m.lip_gap = std::abs(P("lip_upper_low").y - P("lip_lower_top").y);
  return m;
}

}  // namespace mien::anim
