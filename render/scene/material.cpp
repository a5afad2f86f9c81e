#include "render/scene/material.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/read_json.h"

namespace mien::render {

namespace {
// The optional dual-lobe specular and subsurface fields (Material's comments).
void read_skin_layers(const nlohmann::json& m, Material& mat) {
  if (const auto lobe = m.find("specular_lobe_2"); lobe != m.end()) {
    mat.specular_lobe_2_weight = lobe->at("weight").get<float>();
    mat.specular_lobe_2_roughness = lobe->at("roughness").get<float>();
  }
  if (const auto sss = m.find("subsurface"); sss != m.end()) {
    const auto& d = sss->at("mean_free_path_mm");
    mat.mean_free_path_mm = Imath::V3f(d.at(0).get<float>(), d.at(1).get<float>(), d.at(2).get<float>());
    mat.subsurface_own_surface = sss->value("own_surface", false);
  }
}
}  // namespace

std::filesystem::path MaterialLibrary::default_path() { return data_path("looks/materials.json"); }

MaterialLibrary MaterialLibrary::load(const std::filesystem::path& file) {
  const nlohmann::json j = read_json(file, "material file");
  MaterialLibrary lib;
  lib.source_ = file;
  try {
    for (const auto& [name, m] : j.at("materials").items()) {
      Material mat;
      mat.name = name;
      const auto& c = m.at("base_color");
      mat.base_color = Imath::V3f(c.at(0).get<float>(), c.at(1).get<float>(), c.at(2).get<float>());
      mat.roughness = m.value("roughness", 0.5f);
      mat.specular_f0 = m.value("specular_f0", 0.04f);
      mat.metallic = m.value("metallic", 0.0f);
      if (const auto e = m.find("emission"); e != m.end())
        mat.emission = Imath::V3f(e->at(0).get<float>(), e->at(1).get<float>(), e->at(2).get<float>());
      read_skin_layers(m, mat);
      mat.lambertian = m.value("lambertian", false);
      if (const auto d = m.find("dielectric"); d != m.end()) {
        mat.dielectric_ior = d->at("ior").get<float>();
        // Water is 1.33, the cornea 1.376, diamond 2.42: beyond [1, 3] is a typing error.
        if (!(mat.dielectric_ior >= 1.0f && mat.dielectric_ior <= 3.0f))
          throw InputError(file.string(), 0, "material '" + name + "': dielectric ior must be in [1, 3]");
      }
      lib.add(mat);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), 0, e.what());
  }
  return lib;
}

void MaterialLibrary::add(Material m) {
  auto clamp01 = [](float x) { return std::clamp(x, 0.0f, 1.0f); };
  m.base_color = Imath::V3f(clamp01(m.base_color.x), clamp01(m.base_color.y), clamp01(m.base_color.z));
  m.roughness = std::clamp(m.roughness, 0.02f, 1.0f);
  m.specular_f0 = clamp01(m.specular_f0);
  m.metallic = clamp01(m.metallic);
  m.occlusion_strength = clamp01(m.occlusion_strength);
  m.emission = Imath::V3f(std::max(m.emission.x, 0.0f), std::max(m.emission.y, 0.0f), std::max(m.emission.z, 0.0f));
  m.specular_lobe_2_weight = clamp01(m.specular_lobe_2_weight);
  m.specular_lobe_2_roughness = std::clamp(m.specular_lobe_2_roughness, 0.02f, 1.0f);
  // With subsurface scattering, every channel's path is at least a micrometre (far below any
  // tissue's, and it keeps the extinction finite); without, all are zero.
  const bool scatters = m.has_subsurface();
  for (int c = 0; c < 3; ++c) m.mean_free_path_mm[c] = scatters ? std::max(m.mean_free_path_mm[c], 1e-3f) : 0.0f;
  by_name_[m.name] = m;
}

void MaterialLibrary::set_maps(const std::string& name, const TextureMap& base_color, const TextureMap& roughness,
                               const TextureMap& opacity, float alpha_cutoff, const TextureMap& metallic) {
  find(name);  // throws for an unknown name
  Material& m = by_name_.at(name);
  const auto set = [&](const TextureMap& map, TextureMap::Kind kind, int& index) {
    if (!map.empty()) index = add_map(map, kind);
  };
  set(base_color, TextureMap::Kind::color, m.base_color_map);
  set(roughness, TextureMap::Kind::green, m.roughness_map);
  set(opacity, TextureMap::Kind::alpha, m.opacity_map);
  set(metallic, TextureMap::Kind::blue, m.metallic_map);
  m.alpha_cutoff = alpha_cutoff;
}

void MaterialLibrary::set_detail_maps(const std::string& name, const DetailMaps& maps) {
  find(name);  // throws for an unknown name
  Material& m = by_name_.at(name);
  m.normal_map = add_map(maps.normal, TextureMap::Kind::vector);
  m.normal_scale = maps.normal_scale;
  m.occlusion_map = add_map(maps.occlusion, TextureMap::Kind::red);
  m.occlusion_strength = std::clamp(maps.occlusion_strength, 0.0f, 1.0f);
  m.emission_map = add_map(maps.emission, TextureMap::Kind::color);
}

int MaterialLibrary::add_map(const TextureMap& map, TextureMap::Kind kind) {
  if (map.empty()) return -1;
  maps_.push_back(map);
  maps_.back().kind = kind;
  return static_cast<int>(maps_.size()) - 1;
}

const Material& MaterialLibrary::find(const std::string& name) const {
  auto it = by_name_.find(name);
  if (it == by_name_.end())
    throw std::runtime_error("material '" + name + "' is not defined in " + source_.string() +
                             " (looks/materials.json)");
  return it->second;
}

std::vector<Material> MaterialLibrary::resolve(const std::vector<std::string>& names) const {
  std::vector<Material> out;
  out.reserve(names.size());
  for (const auto& n : names) out.push_back(find(n));
  return out;
}

}  // namespace mien::render
