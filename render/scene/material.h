#pragma once
// Materials by name from looks/materials.json. Colours are ACEScg linear.
#include <Imath/ImathVec.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "render/scene/texture.h"

namespace mien::render {

struct Material {
  std::string name;
  Imath::V3f base_color{0.5f};  // diffuse albedo, ACEScg linear, each in [0, 1]
  float roughness = 0.5f;       // GGX roughness (alpha = roughness^2), clamped to [0.02, 1]
  float specular_f0 = 0.04f;    // normal-incidence reflectance (Schlick), [0, 1]
  // A second GGX lobe under the same Fresnel (dual-lobe specular for skin: a highlight and a
  // broader sheen): the specular is (1 - w) GGX(roughness) + w GGX(roughness_2).
  // w = 0 (the default) is the single lobe.
  float specular_lobe_2_weight = 0.0f;  // [0, 1]
  float specular_lobe_2_roughness = 0.3f;  // clamped like roughness
  // Subsurface scattering in place of the diffuse base (render/integrator/subsurface.h): mean
  // free path per channel in millimetres; zero (the default) means no subsurface scattering.
  // base_color is then the medium's multiple-scattering albedo.
  Imath::V3f mean_free_path_mm{0.0f};
  // The walk leaves only through this material's own surface and passes other parts' surfaces
  // inside it (WalkBoundary in render/integrator/subsurface.h): for a closed part that another
  // runs through, the ICT kit's teeth, whose roots are inside the gums.
  bool subsurface_own_surface = false;
  bool has_subsurface() const {
    return mean_free_path_mm.x > 0.0f || mean_free_path_mm.y > 0.0f || mean_free_path_mm.z > 0.0f;
  }
  // Pure Lambert (base_color / pi, no specular lobe, roughness and specular_f0 unused): a matte
  // grey card or backdrop, and the diffuse surface of closed-form light-transport tests.
  bool lambertian = false;
  // A clear, smooth dielectric of this index of refraction (the cornea; render/integrator/
  // dielectric.h) in place of the BSDF above: base_color, roughness and specular_f0 unused.
  // Zero (the default): not a dielectric. Shadow rays pass through it (docs/render.md).
  float dielectric_ior = 0.0f;
  bool is_dielectric() const { return dielectric_ior > 0.0f; }
  // Maps over the surface's texture coordinates, each an index into its library's maps()
  // (render/scene/texture.h); -1: the constant above. The base colour map replaces base_color
  // (ACEScg); the roughness map replaces roughness, and the second lobe keeps its ratio to it
  // (specular_lobe_2_roughness x map / roughness), as a glTF metallic-roughness map's green does.
  int base_color_map = -1;
  int roughness_map = -1;
  int metallic_map = -1;  // the blue of a glTF metallic-roughness map, replacing metallic
  // glTF's surface detail (2.0 specification, 3.9.3): a tangent-space normal map (normalTexture:
  // RGB as data, (2 rgb - 1) (scale, scale, 1) in the tangent frame, green towards the image's
  // top), an occlusion map (occlusionTexture's red, 1 + strength (red - 1), scaling the indirect
  // and ambient light only: render/integrator/path_tracer.h) and an emission map
  // (emissiveTexture, a colour, times `emission`).
  int normal_map = -1;
  float normal_scale = 1.0f;
  int occlusion_map = -1;
  float occlusion_strength = 1.0f;  // [0, 1]
  int emission_map = -1;
  // Emitted radiance, ACEScg linear (glTF's emissiveFactor converted); with emission_map, the
  // map times this. Zero (the default): the surface emits nothing.
  Imath::V3f emission{0.0f};
  bool emits() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
  bool has_maps() const {
    return base_color_map >= 0 || roughness_map >= 0 || metallic_map >= 0 || normal_map >= 0 || occlusion_map >= 0 ||
           emission_map >= 0;
  }
  // The maps multiply the constants (glTF's textures times its factors: a user head's own
  // materials) instead of replacing them (the look's, whose constants are the unmapped surface).
  bool maps_scale_constants = false;
  // glTF's metallic-roughness (2.0 specification, Appendix B): a mix of the dielectric above,
  // weight 1 - metallic, and a conductor whose Fresnel starts at base_color, weight metallic:
  // specular F0 = lerp(specular_f0, base_color, metallic), diffuse base_color (1 - metallic).
  // [0, 1]; 0 (the default) is the dielectric alone.
  float metallic = 0.0f;
  // A cutout (glTF alphaMode MASK: lash cards): where the opacity map (the alpha of the base
  // colour map) reads below alpha_cutoff the surface is a hole for every ray, camera, shadow
  // and walk alike (EmbreeScene::set_cutout). -1: opaque.
  int opacity_map = -1;
  float alpha_cutoff = 0.5f;
  bool is_cutout() const { return opacity_map >= 0; }
  // Scenery rather than subject (a scene's backdrop, render/scene/backdrop.h: the renderer sets
  // it): what the camera sees of it goes to the frame's background layer, and it has no id
  // layer, albedo, normal or depth (frame_image.h). Such materials come after the subject's.
  bool scenery = false;
};

class MaterialLibrary {
 public:
  MaterialLibrary() = default;
  // Reads {"materials": {"skin": {"base_color": [r,g,b], "roughness": x, "specular_f0": y}}};
  // "lambertian": true makes a material pure Lambert; "dielectric": {"ior": n} a smooth
  // dielectric (n in [1, 3]); "metallic": m (default 0) glTF's metallic; "emission": [r,g,b]
  // emitted radiance (default 0).
  // Throws InputError (base/input_error.h) naming the file on a read or format error.
  static MaterialLibrary load(const std::filesystem::path& file);
  // looks/materials.json under the data dir.
  static std::filesystem::path default_path();

  void add(Material m);
  // Gives material `name` maps (an empty TextureMap leaves that one as it is); a non-empty
  // `opacity` makes it a cutout at `alpha_cutoff` (Material::opacity_map). Throws
  // std::runtime_error as find() does.
  void set_maps(const std::string& name, const TextureMap& base_color, const TextureMap& roughness,
                const TextureMap& opacity = {}, float alpha_cutoff = 0.5f, const TextureMap& metallic = {});
  // Gives material `name` glTF's normal, occlusion and emission maps (Material's fields; an
  // empty map leaves that one unset). Throws std::runtime_error as find() does.
  struct DetailMaps {
    TextureMap normal;
    float normal_scale = 1.0f;
    TextureMap occlusion;
    float occlusion_strength = 1.0f;
    TextureMap emission;
  };
  void set_detail_maps(const std::string& name, const DetailMaps& maps);
  bool contains(const std::string& name) const { return by_name_.contains(name); }
  const std::vector<TextureMap>& maps() const { return maps_; }
  // Throws std::runtime_error naming the source file (looks/materials.json) and the name.
  const Material& find(const std::string& name) const;
  // One material per name, in order (e.g. MeshTopology::material_names).
  std::vector<Material> resolve(const std::vector<std::string>& names) const;
  const std::filesystem::path& source() const { return source_; }

 private:
  std::filesystem::path source_{"looks/materials.json"};
  int add_map(const TextureMap& map, TextureMap::Kind kind);  // its index in maps_; -1 for an empty map
  std::map<std::string, Material> by_name_;
  std::vector<TextureMap> maps_;
};

}  // namespace mien::render
