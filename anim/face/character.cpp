#include "anim/face/character.h"

#include "base/input_error.h"
#include "anim/face/embedding.h"

#include <map>
#include <set>
#include <stdexcept>

namespace mien::anim {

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
  static const std::vector<std::string> names(kKeypointNames.begin(), kKeypointNames.end());
  return names;
}

std::vector<bool> bindable_vertices(const Character& c) {
  std::vector<bool> opaque(c.positions.size(), false);
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    const std::size_t m = static_cast<std::size_t>(c.triangle_material[t]);
    if (m < c.material_textures.size() && c.material_textures[m].alpha_cutoff > 0.0f) continue;
    for (int v : c.triangles[t]) opaque[static_cast<std::size_t>(v)] = true;
  }
  std::vector<bool> bindable(c.positions.size());
  for (std::size_t v = 0; v < bindable.size(); ++v) bindable[v] = c.deformable[v] && opaque[v];
  return bindable;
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
  if (!c.triangle_uvs.empty() && c.triangle_uvs.size() != c.triangles.size())
    throw InputError(file, 0, "texture coordinates do not match the triangle count");
  for (std::size_t t = 0; t < c.triangle_uvs.size(); ++t)
    for (int uv : c.triangle_uvs[t])
      if (uv < 0 || uv >= static_cast<int>(c.uvs.size()))
        throw InputError(file, 0, "triangle " + std::to_string(t) + " has an out-of-range texture coordinate");
  if (!c.material_textures.empty() && c.material_textures.size() != c.materials.size())
    throw InputError(file, 0, "material textures do not match the material count");
  if (!c.material_factors.empty() && c.material_factors.size() != c.materials.size())
    throw InputError(file, 0, "material factors do not match the material count");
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
  load_character_mesh(gltf, c);
  c.source = gltf.string();
  load_rig(keypoints, c);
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

  save_character_mesh(c, gltf);
  save_rig(c, keypoints, gltf);
}

}  // namespace mien::anim
