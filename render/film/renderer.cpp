#include "render/film/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "render/film/denoiser.h"
#include "render/film/exr_writer.h"
#include "render/scene/cutout.h"

namespace mien::render {

namespace {
IntegratorSettings settings_from(const RenderPreset& p, const SceneDescription& scene) {
  IntegratorSettings s;
  s.pixel_filter_width = scene.pixel_filter_width;
  s.width = p.width;
  s.height = p.height;
  s.samples_per_pixel = p.samples_per_pixel;
  s.max_depth = p.max_depth;
  s.russian_roulette_depth = p.russian_roulette_depth;
  s.half_buffers = p.denoise;
  return s;
}

// The materials traced under `preset`: without its subsurface walk, the diffuse base stands in.
std::vector<Material> materials_for(const RenderPreset& preset, std::vector<Material> materials) {
  if (!preset.subsurface)
    for (Material& m : materials) m.mean_free_path_mm = Imath::V3f(0.0f);
  return materials;
}

// The look's materials for the traced topology: the subject's, then the backdrop's, scenery.
std::vector<Material> traced_materials(const RenderPreset& preset, const MaterialLibrary& looks, const MeshTopology& traced,
                                       std::size_t subject_materials) {
  std::vector<Material> m = materials_for(preset, looks.resolve(traced.material_names));
  for (std::size_t i = subject_materials; i < m.size(); ++i) m[i].scenery = true;
  return m;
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
      backdrop_(scene_.backdrop ? backdrop_mesh(*scene_.backdrop) : BackdropMesh{}),
      traced_(scene_.backdrop ? with_backdrop(subdivider_.refined_topology(), backdrop_) : subdivider_.refined_topology()),
      materials_(traced_materials(preset, looks, traced_, topology.material_names.size())),
      embree_(std::make_unique<EmbreeScene>(traced_, bvh)),
      tracer_(settings_from(preset, scene_)),
      lights_(scene_.rect_lights()) {
  // Light sampled through a smooth dielectric (the cornea) would be a caustic the path tracer
  // cannot find by next-event estimation; shadow rays pass through it instead.
  const MeshTopology& refined = traced_;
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
  add_backdrop(refined_);
  embree_->update(refined_.positions);
  moving_ = false;
  timings_.geometry_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return trace(frame_number);
}

FrameImage Renderer::render(const FrameMotion& motion, int frame_number) {
  for (const auto& p : {motion.previous, motion.next}) validate_positions(p);
  if (motion.previous.size() != motion.current.size() || motion.next.size() != motion.current.size())
    throw std::invalid_argument("Renderer::render: the neighbouring frames' control positions differ in count");
  // A closed shutter, or a frame whose neighbours hold its pose, is a still frame: one time
  // step and no time drawn, the same pixels as before motion blur.
  const auto same = [&](std::span<const Imath::V3f> other) { return std::equal(other.begin(), other.end(), motion.current.begin()); };
  if (!motion_blur() || (same(motion.previous) && same(motion.next))) return render(motion.current, frame_number);
  validate_positions(motion.current);
  const auto begin = std::chrono::steady_clock::now();
  // The shutter is open for shutter_degrees / 360 of a frame's interval, centred on the frame:
  // from half of it before (on the line to the previous frame's pose) to half of it after.
  const float half_open = 0.5f * scene_.shutter_degrees / 360.0f;
  const std::size_t n = motion.current.size();
  control_open_.resize(n);
  control_close_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    control_open_[i] = motion.current[i] + (motion.previous[i] - motion.current[i]) * half_open;
    control_close_[i] = motion.current[i] + (motion.next[i] - motion.current[i]) * half_open;
  }
  // Subdivision is not linear in the limit normals, so each end of the shutter is refined.
  subdivider_.evaluate(control_open_, refined_);
  subdivider_.evaluate(control_close_, refined_close_);
  add_backdrop(refined_);
  add_backdrop(refined_close_);
  embree_->update(refined_.positions, refined_close_.positions);
  moving_ = true;
  timings_.geometry_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return trace(frame_number);
}

void Renderer::add_backdrop(RefinedFrame& frame) const {
  frame.positions.insert(frame.positions.end(), backdrop_.positions.begin(), backdrop_.positions.end());
  frame.normals.insert(frame.normals.end(), backdrop_.normals.begin(), backdrop_.normals.end());
}

FrameImage Renderer::trace(int frame_number) {
  const auto traced = std::chrono::steady_clock::now();
  // The subject's bounds (the ray offset's scale), without the backdrop's vertices after them.
  const std::size_t subject = refined_.positions.size() - backdrop_.positions.size();
  Imath::Box3f b = bounds_of(std::span(refined_.positions).first(subject));
  if (moving_) b.extendBy(bounds_of(std::span(refined_close_.positions).first(subject)));
  SceneView view;
  view.embree = embree_.get();
  view.topology = &traced_;
  view.positions = refined_.positions;
  view.normals = refined_.normals;
  if (moving_) {
    view.positions_close = refined_close_.positions;
    view.normals_close = refined_close_.normals;
  }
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
  const auto denoised = std::chrono::steady_clock::now();
  timings_.trace_seconds = std::chrono::duration<double>(denoised - traced).count();
  if (preset_.denoise) denoise_frame(image, preset_.samples_per_pixel);
  timings_.denoise_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - denoised).count();
  return image;
}

void Renderer::write_exr(const FrameImage& image, const std::filesystem::path& file) const {
  mien::render::write_exr(image, file);
}

}  // namespace mien::render
