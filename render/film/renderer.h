#pragma once
// The renderer facade the executable uses. Constructed once per character/shot; render()
// once per frame with that frame's control positions. Deterministic: a frame's pixels depend
// only on (construction arguments, control positions, frame number).
#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>

#include <filesystem>
#include <memory>
#include <span>

#include "render/integrator/frame_image.h"
#include "render/integrator/path_tracer.h"
#include "render/scene/material.h"
#include "render/scene/preset.h"
#include "render/scene/scene_description.h"
#include "render/scene/texture.h"
#include "render/subdiv/subdivider.h"
#include "render/subdiv/mesh.h"

namespace mien::render {

class Renderer {
 public:
  // `scene` must be in world space: call SceneDescription::fitted_to_subject(rest_bounds)
  // first for a "space": "subject" description. Throws std::runtime_error when a material name
  // of the topology is missing from `looks`, std::invalid_argument on a bad topology or a
  // subject-space scene; std::runtime_error naming a map of `looks` that cannot be read, or
  // std::invalid_argument when a material has maps and the topology no texture coordinates.
  // `bvh` other than rebuild is for the benchmark (embree_scene.h).
  Renderer(const MeshTopology& topology, const MaterialLibrary& looks,
           const SceneDescription& scene, const RenderPreset& preset,
           BvhUpdate bvh = BvhUpdate::rebuild);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // control_positions.size() must equal topology.vertex_count; throws std::invalid_argument for
  // a position validate_positions refuses. A still frame (no motion blur).
  FrameImage render(std::span<const Imath::V3f> control_positions, int frame_number);
  // A frame and its neighbours' control positions (the previous and the next frame's; a clip's
  // first and last frames give their own for the one missing): the shutter opens and closes on
  // the straight lines to them, centred on the frame (docs/render.md, "Motion blur").
  struct FrameMotion {
    std::span<const Imath::V3f> previous, current, next;
  };
  FrameImage render(const FrameMotion& motion, int frame_number);
  // The preset blurs and the scene's shutter is open (shutter_degrees > 0): the frame's
  // neighbours blur it.
  bool motion_blur() const { return preset_.motion_blur && scene_.shutter_degrees > 0.0f; }
  // Same as mien::render::write_exr.
  void write_exr(const FrameImage& image, const std::filesystem::path& file) const;

  // Where the last render() spent its time: subdivision + BVH update, path tracing, denoising.
  struct Timings {
    double geometry_seconds = 0.0;
    double trace_seconds = 0.0;
    double denoise_seconds = 0.0;  // 0 unless the preset denoises
  };
  const Timings& last_timings() const { return timings_; }

  const RenderPreset& preset() const { return preset_; }
  const MeshTopology& refined_topology() const { return subdivider_.refined_topology(); }

 private:
  FrameImage trace(int frame_number);  // the refined frame(s) in the BVH, path-traced
  void add_backdrop(RefinedFrame& frame) const;  // its positions and normals after the subject's

  RenderPreset preset_;
  SceneDescription scene_;
  Subdivider subdivider_;
  // The scene's backdrop (empty without one), and the refined topology with it: what Embree
  // and the path tracer see; the subject's vertices and triangles first.
  BackdropMesh backdrop_;
  MeshTopology traced_;
  std::vector<Material> materials_;
  std::unique_ptr<EmbreeScene> embree_;
  std::unique_ptr<TextureSet> textures_;  // the looks' maps; null without any
  PathTracer tracer_;
  std::vector<RectLight> lights_;
  RefinedFrame refined_;        // the frame, or with motion blur the shutter's open
  RefinedFrame refined_close_;  // with motion blur, the shutter's close
  bool moving_ = false;         // the last frame had motion blur: open and close differ
  std::vector<Imath::V3f> control_open_, control_close_;
  Timings timings_;
};

// Bounding box of a set of positions (e.g. the rest pose, for fitted_to_subject()).
Imath::Box3f bounds_of(std::span<const Imath::V3f> positions);

}  // namespace mien::render
