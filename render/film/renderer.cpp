#include "render/film/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "render/film/exr_writer.h"
#include "render/scene/cutout.h"

namespace mien::render {

namespace {
IntegratorSettings settings_from(const RenderPreset& p) {
  IntegratorSettings s;
  s.width = p.width;
  s.height = p.height;
  s.samples_per_pixel = p.samples_per_pixel;
  s.max_depth = p.max_depth;
  s.russian_roulette_depth = p.russian_roulette_depth;
  return s;
}

// The materials traced under `preset`: without its subsurface walk, the diffuse base stands in.
std::vector<Material> materials_for(const RenderPreset& preset, std::vector<Material> materials) {
  if (!preset.subsurface)
    for (Material& m : materials) m.mean_free_path_mm = Imath::V3f(0.0f);
  return materials;
}

// Checked before anything expensive (subdivision, Embree) is built.
const SceneDescription& world_space(const SceneDescription& scene) {
  if (scene.subject_space)
    throw std::invalid_argument(
        "Renderer: scene description is in subject space; call fitted_to_subject() first");
  return scene;
}
}  // namespace

Imath::Box3f bounds_of(std::span<const Imath::V3f> positions) {
  Imath::Box3f b;
  for (const auto& p : positions) b.extendBy(p);
  return b;
}

Renderer::Renderer(const MeshTopology& topology, const MaterialLibrary& looks,
                   const SceneDescription& scene, const RenderPreset& preset, BvhUpdate bvh)
    : preset_(preset),
      scene_(world_space(scene)),
      subdivider_(topology, subdiv_level_for(preset, topology.triangles.size())),
      materials_(materials_for(preset, looks.resolve(topology.material_names))),
      embree_(std::make_unique<EmbreeScene>(subdivider_.refined_topology(), bvh)),
      tracer_(settings_from(preset)),
      lights_(scene_.rect_lights()) {
  // Light sampled through a smooth dielectric (the cornea) would be a caustic the path tracer
  // cannot find by next-event estimation; shadow rays pass through it instead.
  const MeshTopology& refined = subdivider_.refined_topology();
  std::vector<unsigned char> transparent(refined.triangles.size());
  for (std::size_t t = 0; t < transparent.size(); ++t)
    transparent[t] = materials_[refined.triangle_material[t]].is_dielectric();
  embree_->set_shadow_transparent(std::move(transparent));
  if (!looks.maps().empty()) {
    if (topology.triangle_uvs.empty())
      for (const Material& m : materials_)
        if (m.has_maps())
          throw std::invalid_argument("Renderer: material '" + m.name + "' has maps but the mesh has no texture coordinates");
    textures_ = std::make_unique<TextureSet>(looks.maps(), ColorConfig(ColorConfig::default_path()));
  }
  install_cutouts(*embree_, refined, materials_, textures_.get());  // the lash cards (cutout.h)
}

Renderer::~Renderer() = default;

FrameImage Renderer::render(std::span<const Imath::V3f> control_positions, int frame_number) {
  validate_positions(control_positions);
  const auto begin = std::chrono::steady_clock::now();
  subdivider_.evaluate(control_positions, refined_);
  embree_->update(refined_.positions);
  const auto traced = std::chrono::steady_clock::now();
  const Imath::Box3f b = bounds_of(refined_.positions);
  SceneView view;
  view.embree = embree_.get();
  view.topology = &subdivider_.refined_topology();
  view.positions = refined_.positions;
  view.normals = refined_.normals;
  view.materials = materials_;
  view.camera = scene_.camera();
  view.lights = lights_;
  view.environment = scene_.environment;
  view.ray_epsilon = std::max(1e-5f * b.size().length(), 1e-7f);
  view.textures = textures_.get();
  {  // the angle between two neighbouring pixels' rays at the image's centre
    const int w = preset_.width, h = preset_.height;
    const Imath::V3f a = view.camera.generate(0.5f * w, 0.5f * h, w, h).direction;
    const Imath::V3f c = view.camera.generate(0.5f * w + 1.0f, 0.5f * h, w, h).direction;
    view.pixel_angle = (a.normalized() - c.normalized()).length();  // the chord: the angle, to 1e-7
  }
  FrameImage image;
  tracer_.render(view, frame_number, image);
  timings_.geometry_seconds = std::chrono::duration<double>(traced - begin).count();
  timings_.trace_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - traced).count();
  return image;
}

void Renderer::write_exr(const FrameImage& image, const std::filesystem::path& file) const {
  mien::render::write_exr(image, file);
}

}  // namespace mien::render
