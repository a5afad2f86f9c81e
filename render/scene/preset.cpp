#include "render/scene/preset.h"

#include <stdexcept>

namespace mien::render {

RenderPreset preset_by_name(std::string_view name) {
  // preview has film's 16:9 framing at a quarter of its width, so a preview frame shows what the
  // final frame will.
  // Minimum refined triangles: 100k at preview (a triangle about 2 pixels wide over a face at
  // 480x270), 400k at film (the same at 1920x1080).
  // preview keeps the diffuse stand-in for subsurface scattering: the demo's whole clip must
  // render in a few minutes on 2 cores, and the walk costs more than the rest of a frame.
  // 8 samples a pixel: tracing is about 95 % of a preview frame, so 8 halves it and brings the
  // demo's 428 frames under issue 6's 5 minutes; the skin is grainier than at 16, the face, its
  // expression and the lips read the same (docs/BENCHMARKS.md, "The preview preset").
  // preview renders stills, as a playblast does: the blur needs each end of the shutter
  // subdivided and a two-step BVH (+17 % of a preview frame's CPU, docs/BENCHMARKS.md), and a
  // preview is for timing and expression, which the frame's own pose shows.
  // film is denoised: 256 samples leave about 3 code values of grain in the SDR view, and
  // samples alone would need about 9 times as many (docs/BENCHMARKS.md, "The film preset's
  // noise"). preview is not: the denoiser costs about 0.4 s of CPU a preview frame, what
  // halving its samples would save, so 4 samples denoised would not make the demo faster
  // (docs/BENCHMARKS.md, "The denoiser"), and preview frames are for judging motion.
  if (name == "preview") return {"preview", 480, 270, 8, 2, 100000, 3, 3, false, false, false};
  if (name == "film") return {"film", 1920, 1080, 256, 3, 400000, 6, 3, true, true, true};
  throw std::invalid_argument("unknown render preset '" + std::string(name) +
                              "' (valid: preview, film)");
}

int subdiv_level_for(const RenderPreset& preset, std::size_t triangles) {
  int level = 0;
  // Each level splits a Loop triangle, or a Catmull-Clark quad (two triangles), into four.
  while (level < preset.subdiv_level && triangles < static_cast<std::size_t>(preset.subdiv_min_triangles)) {
    triangles *= 4;
    ++level;
  }
  return level;
}

std::vector<std::string> preset_names() { return {"preview", "film"}; }

}  // namespace mien::render
