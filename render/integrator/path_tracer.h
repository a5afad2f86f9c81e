#pragma once
// Unidirectional path tracer. Next-event estimation on each rectangular area light (one shadow
// ray per light per vertex) and on an environment map (one shadow ray per vertex, drawn from its
// distribution), each combined with BSDF sampling by multiple importance sampling (power
// heuristic); a gradient environment is reached only by BSDF sampling (full weight). Russian
// roulette after a few bounces. A material's occlusion map (glTF's occlusionTexture) scales all
// light at a vertex but the area lights' direct light; its emission is found by BSDF rays alone;
// a path whose camera ray first meets scenery (the backdrop) is the background's (docs/render.md,
// "Normal, occlusion and emission maps", "Backdrop").
//
// Determinism: each camera sample's random numbers are its pixel's Owen-scrambled Sobol
// sequence, seeded by a hash of (frame, x, y), at index `sample` (sampler.h); rows are
// distributed with tbb::parallel_for but every pixel is accumulated by one task in sample
// order, so the image is bit-identical for any thread count and any frame order.
#include <Imath/ImathVec.h>

#include <span>
#include <vector>

#include "render/integrator/frame_image.h"
#include "render/integrator/pixel_filter.h"
#include "render/scene/camera.h"
#include "render/scene/embree_scene.h"
#include "render/scene/light.h"
#include "render/scene/material.h"
#include "render/subdiv/mesh.h"

namespace mien::render {

struct IntegratorSettings {
  int width = 64;
  int height = 64;
  int samples_per_pixel = 4;
  int max_depth = 3;               // 1 = direct lighting only
  int russian_roulette_depth = 3;  // bounces before roulette
  float pixel_filter_width = kDefaultPixelFilterWidth;  // Blackman-Harris, pixels (pixel_filter.h)
  bool half_buffers = false;  // also fill FrameImage::beauty_even, for the denoiser
};

// Everything the integrator reads for one frame. Non-owning.
struct SceneView {
  const EmbreeScene* embree = nullptr;        // already updated with `positions`
  const MeshTopology* topology = nullptr;     // the refined topology traced
  std::span<const Imath::V3f> positions;      // refined positions
  std::span<const Imath::V3f> normals;        // refined smooth vertex normals
  // Motion blur (docs/render.md, "Motion blur"): the refined positions and normals at the
  // shutter's close; `positions` and `normals` are then its open, and the embree scene has two
  // time steps. Empty: a still frame, and no camera sample draws a time.
  std::span<const Imath::V3f> positions_close;
  std::span<const Imath::V3f> normals_close;
  std::span<const Material> materials;        // indexed by topology->triangle_material
  Camera camera;
  std::span<const RectLight> lights;  // at least one, or none with a sampled environment
  Environment environment;
  float ray_epsilon = 1e-4f;  // offset for secondary rays, in scene units
  // One millimetre in scene units (the subsurface mean free paths of looks/ are in mm); the
  // characters are in metres.
  float millimetre = kSceneMillimetre;
  // The materials' maps (Material::base_color_map, roughness_map), looked up at the hit's
  // texture coordinates (topology->uvs) over a footprint of pixel_angle (radians between
  // neighbouring pixels' rays) times the path's length so far. Null: no material has maps.
  const TextureSet* textures = nullptr;
  float pixel_angle = 0.0f;
};

class PathTracer {
 public:
  explicit PathTracer(const IntegratorSettings& settings);
  const IntegratorSettings& settings() const { return settings_; }
  // Renders into `out` (resized). Throws std::invalid_argument on an inconsistent view.
  void render(const SceneView& view, int frame_number, FrameImage& out) const;

 private:
  IntegratorSettings settings_;
  PixelFilter filter_;
};

}  // namespace mien::render
