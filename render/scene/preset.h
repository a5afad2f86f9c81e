#pragma once
// Quality presets. "preview" is sized so a ~360-frame clip renders in a few minutes on 2 cores
// (see docs/render.md for the measurement); "film" is the final-quality setting.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mien::render {

struct RenderPreset {
  std::string name;
  int width = 480;
  int height = 270;
  int samples_per_pixel = 16;
  int subdiv_level = 2;         // uniform subdivision level at most
  // Fewer levels where the control mesh is already dense: the smallest level (up to
  // subdiv_level) whose refined mesh has at least this many triangles. A 900-triangle mask takes
  // every level; the 47k-triangle ICT head stops one or two levels earlier, as smooth on screen.
  int subdiv_min_triangles = 100000;
  int max_depth = 3;            // path vertices after the camera (1 = direct light only)
  int russian_roulette_depth = 3;  // bounces before Russian roulette starts
  // Random-walk subsurface scattering for materials that have it; false: their diffuse base
  // of the same albedo stands in (the walk's limit of a vanishing mean free path), several
  // times cheaper (docs/render.md, "Subsurface scattering").
  bool subsurface = true;
  // Deformation motion blur where the scene's shutter is open (docs/render.md, "Motion blur");
  // false: every frame is a still at its own pose, whatever the shutter.
  bool motion_blur = true;
  // The beauty denoised from the AOVs (render/film/denoiser.h); the traced one kept beside it.
  bool denoise = false;
};

// The subdivision level a mesh of `triangles` control triangles is refined to under `preset`.
int subdiv_level_for(const RenderPreset& preset, std::size_t triangles);

// "preview" or "film"; throws std::invalid_argument naming the valid presets otherwise.
RenderPreset preset_by_name(std::string_view name);
std::vector<std::string> preset_names();

}  // namespace mien::render
